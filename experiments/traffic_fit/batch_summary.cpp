#include "mast/experiments/traffic_fit/batch_summary.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/traffic_fit/vehicle_fit.hpp"

namespace mast::experiments::traffic_fit {
namespace {

using nlohmann::json;
using Cell = common::CsvTable::Cell;

double number(const json& v) { return v.is_number() ? v.get<double>() : NAN; }

// json at a path of keys, or null.
json at(const json& j, std::initializer_list<const char*> keys) {
  const json* v = &j;
  for (const char* k : keys) {
    if (!v->is_object() || !v->contains(k)) return json();
    v = &(*v)[k];
  }
  return *v;
}

// Linear interpolation between order statistics (Hyndman and Fan's type 7, numpy's default).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

json quantiles(const std::vector<double>& all) {
  std::vector<double> v;
  for (double x : all)
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return {{"n", 0}};
  return {{"n", v.size()}, {"q10", quantile(v, 0.1)}, {"q25", quantile(v, 0.25)}, {"median", quantile(v, 0.5)},
          {"q75", quantile(v, 0.75)}, {"q90", quantile(v, 0.9)}};
}

double median(const std::vector<double>& all) {
  const json q = quantiles(all);
  return q.contains("median") ? q["median"].get<double>() : NAN;
}

// The numeric columns of vehicles.csv, each with how to read it from a record.
struct Column {
  std::string name;
  std::function<json(const json&)> get;
  bool text = false;
};

std::vector<Column> columns_of(const BatchConfig& c) {
  std::vector<Column> cols;
  auto add = [&](std::string name, std::function<json(const json&)> get, bool text = false) {
    cols.push_back({std::move(name), std::move(get), text});
  };
  add("id", [](const json& r) { return at(r, {"id"}); });
  add("class", [](const json& r) { return at(r, {"class"}); }, true);
  add("set", [](const json& r) { return at(r, {"set"}); }, true);
  add("t0_s", [](const json& r) { return at(r, {"t0_s"}); });
  add("validation_t0_s", [](const json& r) { return at(r, {"validation_t0_s"}); });
  add("leader_fraction", [](const json& r) { return at(r, {"leader_fraction"}); });
  add("neighbours", [](const json& r) { return at(r, {"neighbours"}); });
  add("status", [](const json& r) { return at(r, {"status"}); }, true);
  add("evaluations", [](const json& r) { return at(r, {"evaluations"}); });
  for (auto p : c.fit.setup.free) {
    const std::string n = problems::kTrafficParameterNames[static_cast<std::size_t>(p)];
    add(n, [n](const json& r) { return at(r, {"estimate", n.c_str(), "value"}); });
    add(n + "_stderr", [n](const json& r) { return at(r, {"estimate", n.c_str(), "stderr"}); });
    add(n + "_flag", [n](const json& r) { return at(r, {"estimate", n.c_str(), "flag"}); }, true);
  }
  if (c.fit.idm) {
    add("idm_status", [](const json& r) { return at(r, {"idm", "status"}); }, true);
    for (const char* k : kIdmKeysWithUnits) {
      const std::string n = k;
      add("idm_" + n, [n](const json& r) { return at(r, {"idm", "values", n.c_str()}); });
      add("idm_" + n + "_stderr", [n](const json& r) { return at(r, {"idm", "stderr", n.c_str()}); });
      add("idm_" + n + "_flag", [n](const json& r) { return at(r, {"idm", "flags", n.c_str()}); }, true);
    }
  }
  std::vector<std::string> windows = {"cal"};
  if (c.windows.validation_s > 0) windows.push_back("val");
  std::vector<std::string> own = {"model_x_rms_m", "model_y_rms_m", "model_gap_relative",
                                  "cv_x_rms_m",    "cv_y_rms_m",    "cv_gap_relative"};
  std::vector<std::string> pop = {"model_x_rms_m", "model_y_rms_m", "model_gap_relative"};
  if (c.fit.idm)
    for (auto* v : {&own, &pop}) v->insert(v->end(), {"idm_y_rms_m", "idm_gap_relative"});
  for (const auto& w : windows)
    for (const auto& e : own) {
      const std::string key = w + "_" + e;
      add(key, [key](const json& r) { return at(r, {"errors", key.c_str()}); });
    }
  add("pop_from", [](const json& r) { return at(r, {"population", "from"}); }, true);
  for (const auto& w : windows)
    for (const auto& e : pop) {
      const std::string key = w + "_" + e;
      add("pop_" + key, [key](const json& r) { return at(r, {"population", key.c_str()}); });
    }
  return cols;
}

bool solved(const json& r) { return r.value("success", false); }

std::string significant(double v, int digits) {  // as the single fit's report
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace

BatchReport summarise_batch(const BatchConfig& c, const std::vector<fitting::VehicleWindow>& plan,
                            std::vector<json> records, int threads) {
  BatchReport out;
  // The populations: medians over the fitting set's solved fits, pooled ("all") and per class.
  std::vector<std::string> params;
  for (auto p : c.fit.setup.free) params.emplace_back(problems::kTrafficParameterNames[static_cast<std::size_t>(p)]);
  struct Population {
    json model = json::object(), idm = json::object();
    long fits = 0;
  };
  auto population_of = [&](const std::string& cls) {
    Population pop;
    auto member = [&](const json& r) { return r["set"] == "fitting" && solved(r) && (cls == "all" || r["class"] == cls); };
    for (const auto& name : params) {
      std::vector<double> v;
      for (const auto& r : records)
        if (member(r)) v.push_back(number(at(r, {"estimate", name.c_str(), "value"})));
      pop.fits = static_cast<long>(v.size());
      pop.model[name] = number_or_null(median(v));
    }
    for (const char* k : kIdmKeysWithUnits) {
      std::vector<double> v;
      for (const auto& r : records)
        if (member(r) && at(r, {"idm", "success"}) == true) v.push_back(number(at(r, {"idm", "values", k})));
      pop.idm[k] = number_or_null(median(v));
    }
    return pop;
  };
  const Population pooled = population_of("all");
  std::map<std::string, Population> by_class_population;
  if (c.holdout_by_class)
    for (const auto& r : records)
      if (!r.contains("skipped") && !by_class_population.count(r["class"].get<std::string>()))
        by_class_population[r["class"].get<std::string>()] = population_of(r["class"].get<std::string>());
  const json& population = pooled.model;
  const json& idm_population = pooled.idm;
  const long fitting_solved = pooled.fits;
  const bool can_hold_out = fitting_solved > 0;
  if (can_hold_out) {
    auto model_of = [&](const Population& pop) {
      Eigen::VectorXd v = c.fit.setup.fixed.as_vector();
      for (std::size_t q = 0; q < params.size(); ++q)
        v(static_cast<Eigen::Index>(c.fit.setup.free[q])) = pop.model[params[q]].get<double>();
      problems::TrafficParameterValues model = problems::TrafficParameterValues::from_vector(v);
      model.gains.vx_smoothing = c.fit.setup.fixed.gains.vx_smoothing;
      return model;
    };
    auto idm_of = [&](const Population& pop) {  // a class without an IDM fit: the pooled value
      problems::IdmParameters idm;
      Eigen::VectorXd iv = idm.vector();
      for (int k = 0; k < problems::kIdmParameters; ++k) {
        const char* key = kIdmKeysWithUnits[static_cast<std::size_t>(k)];
        const json& m = pop.idm[key].is_number() ? pop.idm[key] : pooled.idm[key];
        if (m.is_number()) iv(k) = m.get<double>();
      }
      return problems::IdmParameters::from_vector(iv);
    };
    std::vector<std::size_t> held;
    for (std::size_t i = 0; i < records.size(); ++i)
      if (records[i]["set"] == "validation" && !records[i].contains("skipped")) held.push_back(i);
    // A held-out vehicle is predicted by its class's population when that class has a solved
    // fit in the fitting set, else by the pooled one.
    std::vector<std::string> source(held.size(), "all");
    for (std::size_t k = 0; k < held.size(); ++k) {
      const auto it = by_class_population.find(records[held[k]]["class"].get<std::string>());
      if (it != by_class_population.end() && it->second.fits > 0) source[k] = it->first;
    }
    run_on_threads(held.size(), threads, [&](std::size_t k) {
      const Population& pop = source[k] == "all" ? pooled : by_class_population.at(source[k]);
      records[held[k]]["population"] = predict_vehicle(c, plan[held[k]], model_of(pop), idm_of(pop));
      records[held[k]]["population"]["from"] = source[k];
    });
  }

  // Tables.
  const std::vector<Column> cols = columns_of(c);
  std::vector<std::string> names, texts;
  for (const auto& col : cols) {
    names.push_back(col.name);
    if (col.text) texts.push_back(col.name);
  }
  out.vehicles = common::CsvTable(names, texts);
  out.skipped = common::CsvTable({"id", "class", "reason"}, {"class", "reason"});
  json skipped = json::array();
  std::map<std::string, std::vector<const json*>> by_class;  // solved fits of each class
  long fitted = 0, n_solved = 0, held_out = 0, held_solved = 0;
  for (const auto& r : records) {
    if (r.contains("skipped")) {
      out.skipped.add_cells({r["id"].get<double>(), r["class"].get<std::string>(), r["skipped"].get<std::string>()});
      skipped.push_back({{"id", r["id"]}, {"class", r["class"]}, {"reason", r["skipped"]}});
      continue;
    }
    ++fitted;
    held_out += r["set"] == "validation" ? 1 : 0;
    std::vector<Cell> row;
    for (const auto& col : cols) {
      const json v = col.get(r);
      if (col.text) row.emplace_back(v.is_string() ? v.get<std::string>() : std::string());
      else row.emplace_back(number(v));
    }
    out.vehicles.add_cells(row);
    if (solved(r)) {
      ++n_solved;
      held_solved += r["set"] == "validation" ? 1 : 0;
      by_class["all"].push_back(&r);
      by_class[r["class"].get<std::string>()].push_back(&r);
    }
  }

  // Distributions per class: every numeric column but the bookkeeping ones.
  auto stats_of = [&](const std::vector<const json*>& rs, const std::function<bool(const std::string&)>& keep) {
    json s = json::object();
    for (const auto& col : cols) {
      if (col.text || !keep(col.name)) continue;
      std::vector<double> v;
      for (const json* r : rs) v.push_back(number(col.get(*r)));
      s[col.name] = quantiles(v);
    }
    return s;
  };
  const auto is_result = [](const std::string& n) {
    return n != "id" && n != "t0_s" && n != "validation_t0_s" && n != "neighbours" && n != "evaluations";
  };
  json classes = json::object();
  for (const auto& [name, rs] : by_class) classes[name] = {{"solved", rs.size()}, {"columns", stats_of(rs, is_result)}};

  json& o = out.outputs;
  const long failed = fitted - n_solved;
  o["counts"] = {{"vehicles", records.size()}, {"fitted", fitted},   {"solved", n_solved},
                 {"failed", failed},           {"skipped", skipped.size()}, {"fitting_set", fitted - held_out},
                 {"validation_set", held_out}};
  o["skipped"] = skipped;
  o["by_class"] = classes;
  json holdout = {{"fraction", c.holdout_fraction}, {"seed", c.holdout_seed}, {"fitting_solved", fitting_solved},
                  {"validation_solved", held_solved}};
  if (can_hold_out) {
    holdout["population"] = population;
    if (c.fit.idm) holdout["idm_population"] = idm_population;
    holdout["by"] = c.holdout_by_class ? "class" : "all";
    for (const auto& [name, pop] : by_class_population) {
      holdout["population_by_class"][name] = {{"fits", pop.fits}, {"model", pop.model}};
      if (c.fit.idm) holdout["population_by_class"][name]["idm"] = pop.idm;
    }
    std::vector<const json*> fit_set, val_set;
    for (const json* r : by_class["all"]) (r->at("set") == "fitting" ? fit_set : val_set).push_back(r);
    holdout["fitting_set"] = stats_of(fit_set, [&](const std::string& n) { return is_result(n) && n.rfind("pop_", 0) != 0; });
    holdout["validation_set"] = stats_of(val_set, is_result);
  } else {
    holdout["note"] = "no solved fit in the fitting set: no population to predict the validation set with";
  }
  o["holdout"] = holdout;
  out.success = n_solved > 0;
  std::ostringstream status;
  status << n_solved << " of " << records.size() << " vehicles solved, " << failed << " failed, " << skipped.size()
         << " skipped";
  out.status = status.str();

  // Report.
  std::ostringstream md;
  auto fmt = [](const json& q, const char* key) {
    return q.contains(key) ? significant(q[key].get<double>(), 4) : std::string("-");
  };
  md << "# Batch identification: " << c.fit.source << "\n\n" << out.status << " (" << fitted - held_out
     << " in the fitting set, " << held_out << " held out for validation).\n\n";
  md << "## Parameters by class (median [q25, q75] over the solved fits)\n\n| class | solved |";
  std::vector<std::string> shown = params;
  if (c.fit.idm)
    for (const char* k : kIdmKeysWithUnits) shown.push_back(std::string("idm_") + k);
  for (const auto& s : shown) md << " " << s << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < shown.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [name, cl] : classes.items()) {
    md << "| " << name << " | " << cl["solved"] << " |";
    for (const auto& s : shown) {
      const json& q = cl["columns"][s];
      md << " " << fmt(q, "median") << " [" << fmt(q, "q25") << ", " << fmt(q, "q75") << "] |";
    }
    md << "\n";
  }
  std::vector<std::string> errs;
  for (const auto& col : cols)
    if (!col.text && (col.name.rfind("cal_", 0) == 0 || col.name.rfind("val_", 0) == 0) && col.name.find("rms") != std::string::npos)
      errs.push_back(col.name);
  md << "\n## Errors by class (median RMS over the solved fits, m)\n\n| class |";
  for (const auto& e : errs) md << " " << e << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < errs.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [name, cl] : classes.items()) {
    md << "| " << name << " |";
    for (const auto& e : errs) md << " " << fmt(cl["columns"][e], "median") << " |";
    md << "\n";
  }
  md << "\n## Held-out prediction\n\n";
  if (can_hold_out) {
    auto values = [&](const json& model) {
      std::string text;
      for (const auto& [k, v] : model.items()) text += " " + k + " = " + (v.is_number() ? significant(v.get<double>(), 4) : "-");
      return text;
    };
    md << "The population (medians of the " << fitting_solved << " solved fits of the fitting set):" << values(population)
       << ".";
    if (c.holdout_by_class) {
      md << " Each held-out vehicle is predicted by its own class's population (the pooled one when its class has no "
            "solved fit in the fitting set):";
      std::vector<std::string> parts;
      for (const auto& [name, pop] : by_class_population)
        parts.push_back(name + " (" + std::to_string(pop.fits) + " fits):" + (pop.fits > 0 ? values(pop.model) : std::string(" none")));
      md << " " << common::join(parts, "; ") << ".";
    }
    md << " On the " << held_solved << " solved vehicles of the validation set (median RMS, m):\n\n"
          "| error | own fit | population |\n|---|---|---|\n";
    const json& vs = holdout["validation_set"];
    for (const auto& e : errs) {
      if (e.find("cv_") != std::string::npos || !vs.contains("pop_" + e)) continue;
      md << "| " << e << " | " << fmt(vs[e], "median") << " | " << fmt(vs["pop_" + e], "median") << " |\n";
    }
  } else {
    md << holdout["note"].get<std::string>() << ".\n";
  }
  md << "\n## Skipped vehicles\n\n";
  if (skipped.empty()) md << "None.\n";
  for (const auto& s : skipped)
    md << "- " << s["id"] << " (" << s["class"].get<std::string>() << "): " << s["reason"].get<std::string>() << "\n";
  out.report = md.str();
  return out;
}

}  // namespace mast::experiments::traffic_fit
