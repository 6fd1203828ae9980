// fuzz/fuzz_common: helpers shared by the libFuzzer targets in fuzz/. The readers under test take
// paths, so each target writes its input to a file under /tmp whose name holds the process id (one
// name per fuzzing process, reused for every input; parallel jobs do not collide) and removes it at
// exit. funcvol::Error is the correct rejection of a bad input; anything else escaping a target
// (another exception, a sanitizer report, a timeout, running out of memory) is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "funcvol/core/error.h"

namespace funcvol::fuzz {

namespace fs = std::filesystem;

// /tmp/funcvol-fuzz-TARGET-PID (a file or a directory, as the target needs); removed at exit.
inline const fs::path& scratch_path(const std::string& target) {
  static const fs::path path = [&] {
    fs::path p =
        fs::temp_directory_path() / ("funcvol-fuzz-" + target + "-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove_all(p, ec);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_path(""), ignored);
    });
    return p;
  }();
  return path;
}

inline void write_file(const fs::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) std::abort();  // the scratch disk is broken, not the input: stop loudly
}

// Called with every funcvol::Error a target catches; prints it when FUNCVOL_FUZZ_VERBOSE is set
// (to see why a seed is rejected: FUNCVOL_FUZZ_VERBOSE=1 build-fuzz/fuzz/fuzz_csv FILE…).
inline void rejected(const funcvol::Error& e) {
  static const bool verbose = std::getenv("FUNCVOL_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace funcvol::fuzz
