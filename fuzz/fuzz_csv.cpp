// fuzz target `csv`: a CSV file (io/csv_reader.cpp) through open_series, every step read. The
// input is the file's text. A first line "#field=SPEC" (a comment to the reader) is also passed as
// ReadOptions::field ("velocity:magnitude", "T"), so named and vector fields are fuzzed too.
#include "funcvol/io/series_reader.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const funcvol::fuzz::fs::path file = [] {
    auto p = funcvol::fuzz::scratch_path("csv");
    funcvol::fuzz::fs::create_directories(p);
    return p / "input.csv";
  }();
  const std::string_view text = funcvol::fuzz::as_text(data, size);
  funcvol::fuzz::write_file(file, text);
  funcvol::ReadOptions options;
  if (text.starts_with("#field=")) options.field = text.substr(7, text.find('\n') - 7);
  try {
    auto series = funcvol::open_series(file.string(), options);
    for (std::size_t i = 0; i < series->step_count(); ++i) (void)series->read_step(i);
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);  // the correct rejection
  }
  return 0;
}
