// fuzz target `raw_series`: a funcvol raw series (io/raw_series.h) through open_series, every step
// read. The input is series.json's text, optionally followed by a NUL byte and the bytes of one
// data file, d.f32 (JSON text holds no raw NUL). Beside them the directory holds fixed valid data
// files for a 4×4×4 grid, as `funcvol gen --size 4 --steps 3` names them: magnitude_000K.f32 and
// value_000K.f32 (64 floats, K = 0..2) and points.f32 (64 × 3 floats on the grid).
#include <cstring>
#include <vector>

#include "funcvol/io/series_reader.h"
#include "fuzz_common.h"

namespace {

using funcvol::fuzz::fs::path;

void write_floats(const path& file, const std::vector<float>& v) {
  funcvol::fuzz::write_file(file,
                            {reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)});
}

const path& series_dir() {
  static const path dir = [] {
    const path d = funcvol::fuzz::scratch_path("raw_series");
    funcvol::fuzz::fs::create_directories(d);
    std::vector<float> values(64), points;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
          for (float c : {i / 3.0f, j / 3.0f, k / 3.0f}) points.push_back(c);
    for (int step = 0; step < 3; ++step) {
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.01f * float(i) + float(step);
      const std::string n = "_000" + std::to_string(step) + ".f32";
      write_floats(d / ("magnitude" + n), values);
      write_floats(d / ("value" + n), values);
    }
    write_floats(d / "points.f32", points);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const path& dir = series_dir();
  const std::string_view input = funcvol::fuzz::as_text(data, size);
  const std::size_t nul = input.find('\0');
  funcvol::fuzz::write_file(dir / "series.json", input.substr(0, nul));
  std::error_code ec;
  funcvol::fuzz::fs::remove(dir / "d.f32", ec);
  if (nul != std::string_view::npos)
    funcvol::fuzz::write_file(dir / "d.f32", input.substr(nul + 1));
  try {
    auto series = funcvol::open_series(dir.string());
    for (std::size_t i = 0; i < series->step_count(); ++i) (void)series->read_step(i);
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);  // the correct rejection
  }
  return 0;
}
