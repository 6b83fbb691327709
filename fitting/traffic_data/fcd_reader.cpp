#include "mast/fitting/traffic_data/fcd_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"
#include "mast/fitting/traffic_data/road_axis.hpp"

namespace mast::fitting {
namespace {

using common::at_line;
using common::shortest;

struct Attribute {
  std::string name, value;
  std::size_t column = 0;  // 1-based, of the name
};

// One tag, '<' to '>' inclusive, with the place of its '<'.
struct Tag {
  std::string text;
  std::size_t line = 0, column = 0;
};

class Place {
 public:
  Place(const std::string& source, const Tag& tag) : source_(source), tag_(tag) {}
  // The column is exact when the tag lies on one line (SUMO writes one tag per line).
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    const bool one_line = tag_.text.find('\n') == std::string::npos;
    throw std::invalid_argument(source_ + ":" + std::to_string(tag_.line) + ":" +
                                (one_line ? std::to_string(tag_.column + offset) + ": " : std::string(" ")) + what);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(at_line(source_, tag_.line) + what);
  }

 private:
  const std::string& source_;
  const Tag& tag_;
};

std::string decode_entities(const std::string& s, const Place& place, std::size_t offset) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t e = s.find(';', i);
    const std::string ent = e == std::string::npos ? s.substr(i) : s.substr(i, e - i + 1);
    if (ent == "&amp;") out += '&';
    else if (ent == "&lt;") out += '<';
    else if (ent == "&gt;") out += '>';
    else if (ent == "&quot;") out += '"';
    else if (ent == "&apos;") out += '\'';
    else place.fail(offset + i, "unknown entity '" + ent + "' in an attribute value");
    i += ent.size() - 1;
  }
  return out;
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The element name and attributes of a start or empty-element tag.
std::string scan_element(const Tag& tag, const Place& place, std::vector<Attribute>& attributes, bool& empty) {
  const std::string& s = tag.text;
  std::size_t end = s.size() - 1;  // the '>'
  empty = end > 0 && s[end - 1] == '/';
  if (empty) --end;
  std::size_t i = 1;
  while (i < end && !space(s[i])) ++i;
  std::string name = s.substr(1, i - 1);
  if (name.empty()) place.fail(0, "tag without an element name");
  attributes.clear();
  while (true) {
    while (i < end && space(s[i])) ++i;
    if (i >= end) break;
    const std::size_t b = i;
    while (i < end && !space(s[i]) && s[i] != '=') ++i;
    Attribute a;
    a.name = s.substr(b, i - b);
    a.column = b;
    while (i < end && space(s[i])) ++i;
    if (i >= end || s[i] != '=') place.fail(b, "attribute '" + a.name + "' of <" + name + "> has no '=' and value");
    ++i;
    while (i < end && space(s[i])) ++i;
    if (i >= end || (s[i] != '"' && s[i] != '\'')) {
      place.fail(i, "attribute '" + a.name + "' of <" + name + ">: the value is not in quotes");
    }
    const char q = s[i];
    const std::size_t close = s.find(q, i + 1);
    if (close == std::string::npos || close >= end) {
      place.fail(i, "attribute '" + a.name + "' of <" + name + ">: the value has no closing quote");
    }
    a.value = decode_entities(s.substr(i + 1, close - i - 1), place, i + 1);
    i = close + 1;
    if (i < end && !space(s[i])) place.fail(i, "attribute '" + a.name + "' of <" + name + ">: no space after the value");
    attributes.push_back(std::move(a));
  }
  return name;
}

struct Sample {
  double t = 0, fx = 0, fy = 0, angle = 0, speed = 0;
  std::size_t line = 0;
};

struct Vehicle {
  std::string type;
  std::vector<Sample> samples;
};

void check_options(const FcdOptions& o, const std::string& source) {
  const auto positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0))
      throw std::invalid_argument(source + ": FCD option " + name + " = " + shortest(v) + " m must be finite and > 0");
  };
  positive(o.default_length, "default_length");
  positive(o.default_width, "default_width");
  for (const auto& [type, length] : o.type_lengths) positive(length, ("length of type '" + type + "'").c_str());
  for (const auto& [type, width] : o.type_widths) positive(width, ("width of type '" + type + "'").c_str());
  if (!std::isfinite(o.road_width) || o.road_width < 0)
    throw std::invalid_argument(source + ": FCD option road_width = " + shortest(o.road_width) + " m must be finite and >= 0");
  if (!std::isfinite(o.margin) || o.margin < 0)
    throw std::invalid_argument(source + ": FCD option margin = " + shortest(o.margin) + " m must be finite and >= 0");
  const bool origin = !o.road_origin.empty(), direction = !o.road_direction.empty();
  if (origin != direction || (origin && (o.road_origin.size() != 2 || o.road_direction.size() != 2))) {
    throw std::invalid_argument(source + ": FCD options road_origin and road_direction: give both as {x, y} "
                                "(a point of the left edge, the direction of travel) or neither (principal axis)");
  }
}

}  // namespace

TrajectorySet parse_fcd(std::istream& in, const std::string& source, const FcdOptions& options) {
  check_options(options, source);
  std::vector<Vehicle> vehicles;
  std::unordered_map<std::string, int> id_of;
  std::vector<std::string> names;
  std::vector<std::pair<std::string, std::size_t>> open;  // element stack: name, line
  bool root_seen = false, root_closed = false;
  double time = 0;
  std::size_t time_line = 0;  // 0: no timestep yet
  std::vector<Attribute> attributes;

  const auto number = [&](const Place& place, const std::string& element, const char* name) {
    for (const auto& a : attributes) {
      if (a.name != name) continue;
      double v = 0;
      if (!common::parse_number(a.value, v)) place.fail(a.column, "attribute '" + a.name + "' of <" + element + ">: '" + a.value + "' is not a number");
      if (!std::isfinite(v)) place.fail(a.column, "attribute '" + a.name + "' of <" + element + ">: value " + a.value + " is not finite");
      return v;
    }
    place.fail(std::string("<") + element + "> has no attribute '" + name + "'");
  };
  const auto text = [&](const char* name) -> const std::string* {
    for (const auto& a : attributes)
      if (a.name == name) return &a.value;
    return nullptr;
  };

  const auto handle = [&](const Tag& tag) {
    const Place place(source, tag);
    const std::string& s = tag.text;
    if (s.rfind("<?", 0) == 0) {
      if (s.size() < 4 || s[s.size() - 2] != '?') place.fail(0, "processing instruction not closed by '?>'");
      return;
    }
    if (s.rfind("<!", 0) == 0) return;  // <!DOCTYPE ...>
    if (s.rfind("</", 0) == 0) {
      const std::string name(common::trim(std::string_view(s).substr(2, s.size() - 3)));
      if (open.empty() || open.back().first != name) {
        place.fail(0, "closing tag </" + name + "> " +
                          (open.empty() ? std::string("without an open element")
                                        : "does not match <" + open.back().first + "> opened on line " +
                                              std::to_string(open.back().second)));
      }
      open.pop_back();
      if (open.empty()) root_closed = true;
      return;
    }
    bool empty = false;
    const std::string name = scan_element(tag, place, attributes, empty);
    if (root_closed) place.fail(0, "element <" + name + "> after the end of <fcd-export>");
    if (!root_seen) {
      if (name != "fcd-export") place.fail(0, "root element <" + name + "> is not <fcd-export>");
      root_seen = true;
    } else if (name == "timestep") {
      if (open.size() != 1) place.fail(0, "<timestep> inside <" + open.back().first + ">, expected directly in <fcd-export>");
      const double t = number(place, name, "time");
      if (time_line != 0 && !(t > time)) {
        place.fail("<timestep> time " + shortest(t) + " s is not after " + shortest(time) + " s on line " +
                   std::to_string(time_line) + "; time must be strictly increasing");
      }
      time = t;
      time_line = tag.line;
    } else if (name == "vehicle") {
      if (open.empty() || open.back().first != "timestep") place.fail(0, "<vehicle> outside a <timestep>");
      const std::string* id = text("id");
      if (id == nullptr) place.fail("<vehicle> has no attribute 'id'");
      Sample smp;
      smp.t = time;
      smp.fx = number(place, name, "x");
      smp.fy = number(place, name, "y");
      smp.angle = number(place, name, "angle");
      smp.speed = number(place, name, "speed");
      smp.line = tag.line;
      const auto [it, fresh] = id_of.try_emplace(*id, static_cast<int>(vehicles.size()));
      if (fresh) {
        names.push_back(*id);
        vehicles.emplace_back();
        const std::string* type = text("type");
        vehicles.back().type = type ? *type : "DEFAULT_VEHTYPE";
      }
      Vehicle& v = vehicles[static_cast<std::size_t>(it->second)];
      if (!v.samples.empty() && !(smp.t > v.samples.back().t)) {
        place.fail("vehicle '" + *id + "' twice at time " + shortest(smp.t) + " s, first on line " +
                   std::to_string(v.samples.back().line));
      }
      v.samples.push_back(smp);
    }
    if (!empty) open.emplace_back(name, tag.line);
  };

  // The scanner: tags may span lines (a comment or a long element); text between tags must be
  // white space, as in SUMO's output.
  Tag tag;
  bool in_tag = false, in_comment = false;
  char quote = 0;
  std::size_t comment_line = 0;
  common::for_each_stream_line(in, [&](std::string_view line, std::size_t line_no) {
    std::size_t pos = 0;
    while (pos < line.size()) {
      if (in_comment) {
        const std::size_t e = line.find("-->", pos);
        if (e == std::string_view::npos) return;
        in_comment = false;
        pos = e + 3;
        continue;
      }
      if (in_tag) {
        std::size_t i = pos;
        for (; i < line.size(); ++i) {
          if (quote != 0) {
            if (line[i] == quote) quote = 0;
          } else if (line[i] == '"' || line[i] == '\'') {
            quote = line[i];
          } else if (line[i] == '>') {
            break;
          } else if (line[i] == '<') {
            throw std::invalid_argument(source + ":" + std::to_string(line_no) + ":" + std::to_string(i + 1) +
                                        ": '<' inside the tag opened on line " + std::to_string(tag.line) +
                                        " (a tag not closed by '>')");
          }
        }
        tag.text.append(line.substr(pos, i - pos));
        if (i == line.size()) {
          tag.text += '\n';
          return;
        }
        tag.text += '>';
        in_tag = false;
        pos = i + 1;
        handle(tag);
        continue;
      }
      const std::size_t lt = line.find('<', pos);
      const auto between = common::trim(line.substr(pos, lt == std::string_view::npos ? std::string_view::npos : lt - pos));
      if (!between.empty()) {
        throw std::invalid_argument(source + ":" + std::to_string(line_no) + ":" +
                                    std::to_string(line.find_first_not_of(" \t", pos) + 1) + ": text '" +
                                    std::string(between.substr(0, 40)) + "' outside a tag");
      }
      if (lt == std::string_view::npos) return;
      if (line.substr(lt, 4) == "<!--") {
        in_comment = true;
        comment_line = line_no;
        pos = lt + 4;
        continue;
      }
      in_tag = true;
      quote = 0;
      tag.text.assign(1, '<');  // (assigning the literal trips GCC 12's false -Wrestrict)
      tag.line = line_no;
      tag.column = lt + 1;
      pos = lt + 1;
    }
    if (in_tag) tag.text += '\n';
  });
  if (in_comment) throw std::invalid_argument(at_line(source, comment_line) + "comment not closed by '-->'");
  if (in_tag) throw std::invalid_argument(at_line(source, tag.line) + "tag not closed by '>' before the end of the file");
  if (!root_seen) throw std::invalid_argument(source + ": no <fcd-export> element");
  if (!open.empty()) {
    throw std::invalid_argument(at_line(source, open.back().second) + "element <" + open.back().first +
                                "> is not closed before the end of the file");
  }

  // Centres and velocities in the network frame.
  std::vector<std::string> types;
  std::vector<int> cls(vehicles.size());
  std::vector<double> length(vehicles.size()), width(vehicles.size());
  std::vector<std::vector<double>> cx(vehicles.size()), cy(vehicles.size()), ux(vehicles.size()), uy(vehicles.size());
  std::vector<double> all_x, all_y;
  double mx = 0, my = 0;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const Vehicle& v = vehicles[k];
    const auto it = std::find(types.begin(), types.end(), v.type);
    cls[k] = static_cast<int>(it - types.begin());
    if (it == types.end()) types.push_back(v.type);
    const auto tl = options.type_lengths.find(v.type);
    length[k] = tl != options.type_lengths.end() ? tl->second : options.default_length;
    const auto tw = options.type_widths.find(v.type);
    width[k] = tw != options.type_widths.end() ? tw->second : options.default_width;
    if (v.samples.size() < 2) continue;
    ++kept;
    for (const Sample& s : v.samples) {
      const double a = s.angle * M_PI / 180, hx = std::sin(a), hy = std::cos(a);
      cx[k].push_back(s.fx - length[k] / 2 * hx);
      cy[k].push_back(s.fy - length[k] / 2 * hy);
      ux[k].push_back(s.speed * hx);
      uy[k].push_back(s.speed * hy);
      all_x.push_back(cx[k].back());
      all_y.push_back(cy[k].back());
    }
    mx += cx[k].back() - cx[k].front();
    my += cy[k].back() - cy[k].front();
  }
  if (kept == 0) {
    throw std::invalid_argument(source + ": no vehicle with 2 or more samples (" + std::to_string(vehicles.size()) +
                                " vehicles, " + (time_line ? "last timestep on line " + std::to_string(time_line) : std::string("no timestep")) + ")");
  }

  const bool given = !options.road_origin.empty();
  const RoadAxis axis = given ? road_axis_through(options.road_origin[0], options.road_origin[1], options.road_direction[0],
                                                  options.road_direction[1], source + ": FCD options")
                              : principal_road_axis(all_x, all_y, mx, my);
  FootprintExtent extent;
  for (std::size_t k = 0; k < vehicles.size(); ++k)
    for (std::size_t i = 0; i < cx[k].size(); ++i) extent.add(axis, cx[k][i], cy[k][i], width[k] / 2);
  const double y0 = given ? 0.0 : extent.along_min;
  const double left_edge = given ? 0.0 : extent.left + options.margin;

  TrajectorySet set;
  set.source = source;
  set.names = names;
  set.class_names = types;
  set.road_width = options.road_width > 0 ? options.road_width
                   : given                ? -extent.right + options.margin
                                          : extent.left - extent.right + 2 * options.margin;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    if (cx[k].empty()) continue;
    VehicleTrajectory out;
    out.id = static_cast<int>(k);
    out.length = length[k];
    out.width = width[k];
    out.vehicle_class = cls[k];
    for (std::size_t i = 0; i < cx[k].size(); ++i) {
      const Sample& s = vehicles[k].samples[i];
      out.t.push_back(s.t);
      out.y.push_back(axis.along(cx[k][i], cy[k][i]) - y0);
      out.x.push_back(left_edge - axis.across(cx[k][i], cy[k][i]));
      out.vy.push_back(ux[k][i] * axis.axis_x + uy[k][i] * axis.axis_y);
      out.vx.push_back(-(ux[k][i] * axis.normal_x + uy[k][i] * axis.normal_y));
      out.line.push_back(s.line);
    }
    set.vehicles.push_back(std::move(out));
  }
  return set;
}

TrajectorySet read_fcd(const std::filesystem::path& file, const FcdOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open SUMO FCD file");
  return parse_fcd(in, file.string(), options);
}

}  // namespace mast::fitting
