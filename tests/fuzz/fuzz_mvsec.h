// Fuzz entry of the MVSEC HDF5 reader (io::openMvsecDataset): the bytes are written to a
// scratch file (HDF5 reads files, not memory) and every stream is read to its end. Rejection
// with a std::runtime_error (RecordError) is fine; a crash, another exception or a broken
// invariant of accepted data (std::logic_error) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gpeio::fuzz {

/// 1 if the input was read completely, 0 if it was rejected with a runtime_error.
int runMvsecTarget(const std::uint8_t* data, std::size_t size, std::string* why = nullptr);

/// The seed inputs of the target, by corpus file name (valid_* read, reject_* refused):
/// small files of MVSEC's layout, byte-identical on every call.
std::vector<std::pair<std::string, std::string>> mvsecSeeds();

}  // namespace gpeio::fuzz
