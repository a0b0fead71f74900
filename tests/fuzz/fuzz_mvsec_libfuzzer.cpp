// libFuzzer entry of the MVSEC HDF5 reader (fuzz_mvsec.h); seeds in corpus/mvsec/.
#include "fuzz_mvsec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gpeio::fuzz::runMvsecTarget(data, size, nullptr);
  return 0;
}
