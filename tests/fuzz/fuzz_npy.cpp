// The binary estimate table's reader (rundir/npy.hpp) on one file's bytes: refused with an
// InputError, or read into columns all of the header's row count.
#include "fuzz_support.hpp"
#include "iceload/rundir/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  const fuzz::ScratchDir dir;
  dir.write("estimate.npy", fuzz::as_text(data, size));
  fuzz::refusal_is_fine([&] {
    const rundir::NpyTable t = rundir::read_npy_table(dir.path() / "estimate.npy");
    if (t.names.size() != t.columns.size()) fuzz::finding("names and columns differ in number");
    for (const auto& c : t.columns)
      if (c.size() != t.columns[0].size()) fuzz::finding("columns of different lengths");
  });
  return 0;
}
