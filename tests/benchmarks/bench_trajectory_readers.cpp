// Reading speed of every trajectory reader on synthetic files of about 10^5 rows, generated in
// memory in each format's published layout (highD through three files in a temporary
// directory, the reader taking paths). Counter rows_per_s; docs/benchmarks.md divides each by
// the mast CSV reader's of the same run.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mast/fitting/traffic_data/trajectory_formats.hpp"

namespace {

namespace mf = mast::fitting;
constexpr int kVehicles = 100, kSteps = 1000;  // 10^5 rows

std::string csv_text() {
  std::ostringstream s;
  s << "id,t,x,y,vx,vy,length,width,class\n";
  for (int v = 0; v < kVehicles; ++v)
    for (int k = 0; k < kSteps; ++k)
      s << v << "," << 0.1 * k << "," << 1.75 + 0.01 * v << "," << 30.0 * v + 1.3 * k << ",0,13,4.5,1.8,0\n";
  return s.str();
}

std::string fcdata_text() {  // one follower, one leader: a row per step
  std::ostringstream s;
  s << "# t[s] pos[m] v[m/s] lane gap[m] ID leadID leadCl\n";
  for (int k = 0; k < kVehicles * kSteps; ++k) s << 0.1 * k << " " << 1.3 * k << " 13 2 20.5 24 11 2\n";
  return s.str();
}

std::string songdo_text() {
  std::ostringstream s;
  s << "Vehicle_ID,Timestamp,Frame_Number,Ortho_X,Ortho_Y,Local_X,Local_Y,Latitude,Longitude,Vehicle_Length,"
       "Vehicle_Width,Vehicle_Class,Vehicle_Speed,Vehicle_Acceleration,Road_Section,Lane_Number,Visibility\n";
  for (int v = 0; v < kVehicles; ++v)
    for (int k = 0; k < kSteps; ++k)
      s << v << ",2022-10-04 08:00:00.000," << k << ",1,1," << 198000.0 + 1.3 * k << "," << 545000.0 + 0.01 * v
        << ",37.38,126.65,4.5,1.8,0,40,0,1_2,1,True\n";
  return s.str();
}

std::string ngsim_text() {
  std::ostringstream s;
  s << "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,v_length,v_Width,v_Class,"
       "v_Vel,v_Acc,Lane_ID,O_Zone,D_Zone,Int_ID,Section_ID,Direction,Movement,Preceding,Following,Space_Headway,"
       "Time_Headway,Location\n";
  for (int v = 0; v < kVehicles; ++v)
    for (int k = 0; k < kSteps; ++k)
      s << v << "," << k << ",1000," << 1118846980200LL + 100 * k << "," << 6.0 + 0.1 * v << "," << 4.3 * k
        << ",6451203.7,1873252.1,15.0,6.0,2,43.0,0.0,2,,,,,,,0,0,0.0,0.0,us-101\n";
  return s.str();
}

std::string fcd_text() {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fcd-export>\n";
  for (int k = 0; k < kSteps; ++k) {
    s << "    <timestep time=\"" << 0.1 * k << "\">\n";
    for (int v = 0; v < kVehicles; ++v)
      s << "        <vehicle id=\"veh" << v << "\" x=\"" << 1.3 * k + 30 * v << "\" y=\"" << 50 - 0.01 * v
        << "\" angle=\"90.00\" type=\"DEFAULT_VEHTYPE\" speed=\"13.00\" pos=\"" << 1.3 * k
        << "\" lane=\"E0_0\" slope=\"0.00\"/>\n";
    s << "    </timestep>\n";
  }
  s << "</fcd-export>\n";
  return s.str();
}

std::filesystem::path highd_files() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / "mast_bench_highd";
    std::filesystem::create_directories(d);
    std::ofstream(d / "01_recordingMeta.csv") << "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,8.51;12.59;16.43,21.00;24.96;28.80\n";
    std::ofstream meta(d / "01_tracksMeta.csv");
    meta << "id,width,height,initialFrame,finalFrame,numFrames,class,drivingDirection\n";
    for (int v = 0; v < kVehicles; ++v) meta << v + 1 << ",4.5,1.8,1," << kSteps << "," << kSteps << ",Car,2\n";
    std::ofstream tracks(d / "01_tracks.csv");
    tracks << "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration,frontSightDistance,"
              "backSightDistance,dhw,thw,ttc,precedingXVelocity,precedingId,followingId,leftPrecedingId,"
              "leftAlongsideId,leftFollowingId,rightPrecedingId,rightAlongsideId,rightFollowingId,laneId\n";
    for (int v = 0; v < kVehicles; ++v)
      for (int k = 1; k <= kSteps; ++k)
        tracks << k << "," << v + 1 << "," << 1.3 * k << "," << 22.0 + 0.01 * v
               << ",4.5,1.8,32.5,0.01,0.0,0.0,400.0,10.0,0.0,0.0,0.0,0.0,0,0,0,0,0,0,0,0,3\n";
    return d;
  }();
  return dir / "01_tracks.csv";
}

void rows_per_s(benchmark::State& state, std::size_t rows) {
  state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}

std::size_t samples(const mf::TrajectorySet& set) {
  std::size_t n = 0;
  for (const auto& v : set.vehicles) n += v.size();
  return n;
}

void BM_ReadCsv(benchmark::State& state) {
  const std::string text = csv_text();
  std::size_t rows = 0;
  for (auto _ : state) rows = samples(mf::parse_trajectories(text, "bench.csv"));
  rows_per_s(state, rows);
}
void BM_ReadFcdata(benchmark::State& state) {
  const std::string text = fcdata_text();
  std::size_t rows = 0;
  for (auto _ : state) rows = samples(mf::parse_fcdata(text, "bench.FCdata")) / 2;  // two vehicles per line
  rows_per_s(state, rows);
}
void BM_ReadSongdo(benchmark::State& state) {
  const std::string text = songdo_text();
  std::size_t rows = 0;
  for (auto _ : state) rows = samples(mf::parse_songdo(text, "bench.csv"));
  rows_per_s(state, rows);
}
void BM_ReadNgsim(benchmark::State& state) {
  const std::string text = ngsim_text();
  std::size_t rows = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    rows = samples(mf::parse_ngsim(in, "bench.csv"));
  }
  rows_per_s(state, rows);
}
void BM_ReadHighd(benchmark::State& state) {
  const auto path = highd_files();
  std::size_t rows = 0;
  for (auto _ : state) rows = samples(mf::read_highd(path));
  rows_per_s(state, rows);
}
void BM_ReadFcd(benchmark::State& state) {
  const std::string text = fcd_text();
  std::size_t rows = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    rows = samples(mf::parse_fcd(in, "bench.xml"));
  }
  rows_per_s(state, rows);
}

}  // namespace

BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadFcdata)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadSongdo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadNgsim)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadHighd)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadFcd)->Unit(benchmark::kMillisecond);
