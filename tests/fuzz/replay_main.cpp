// Replays fuzz inputs through a libFuzzer target built with the normal compiler (no libFuzzer): every regular
// file of the folders (or files) named on the command line is passed once to LLVMFuzzerTestOneInput. Used by
// the ctest entries fuzz_replay.<target> so that the seed corpus and every past finding
// (tests/fuzz/crashes/<target>/) run as regression tests in every preset. A finding aborts (assert,
// sanitizer, uncaught exception); exit 0 = all passed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& p) {
  std::vector<std::filesystem::path> out;
  if (std::filesystem::is_regular_file(p)) {
    out.push_back(p);
  } else if (std::filesystem::is_directory(p)) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(p)) {
      if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  std::size_t replayed = 0;
  for (int i = 1; i < argc; ++i) {
    for (const auto& file : inputs_of(argv[i])) {
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::printf("replay %s (%zu bytes)\n", file.c_str(), bytes.size());
      std::fflush(stdout);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
  }
  std::printf("%zu inputs replayed, no finding\n", replayed);
  if (replayed == 0) {
    std::fprintf(stderr, "no input found in the folders given (the seed corpus must not be empty)\n");
    return 1;
  }
  return 0;
}
