// libFuzzer entry: one binary per target. GPEIO_FUZZ_TARGET names an io parser (a Target
// enum name, fuzz_entry.h) or, with GPEIO_FUZZ_LOADER, a loader entry of fuzz_loaders.h.
#include "fuzz_entry.h"
#include "fuzz_loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#ifdef GPEIO_FUZZ_LOADER
  gpeio::fuzz::GPEIO_FUZZ_LOADER(data, size, nullptr);
#else
  gpeio::fuzz::runTarget(gpeio::fuzz::Target::GPEIO_FUZZ_TARGET, data, size);
#endif
  return 0;
}
