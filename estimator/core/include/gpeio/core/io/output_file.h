// Checked output files (namespace gpeio::io): every output of the library and of the tools
// goes through OutputFile, so a file is either complete or clearly not.
//   * Replace mode: bytes go to PATH.partial; commit() flushes, closes and renames it to PATH
//     (atomic on one file system). Destroyed without commit() (an exception, an interrupt),
//     PATH.partial is removed and PATH is untouched.
//   * Append mode: bytes are appended to PATH; commit() flushes and fsyncs. Destroyed without
//     commit() or after a failed write, PATH is truncated back to its size before the append,
//     so a half-written line never stays.
// Every write, flush, close and rename is checked; failures throw OutputError whose what() is
// "<PATH>: <step> failed: <strerror>", e.g. "out/trajectory.txt: write failed: No space left
// on device". Formatted output (operator<<) through stream() throws the same errors.
//
// Test-only fault hook: the environment variable GPEIO_TEST_FULL_DISK, a comma-separated list
// of file names (the last component of PATH) or "*" for every file, makes the matching
// OutputFiles write to /dev/full instead, so their writes fail with ENOSPC exactly as on a full
// disk. It exists so tests can drive whole commands into a full disk; nothing sets it otherwise.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gpeio::io {

/// A failed output step; what() = "<path>: <step> failed: <strerror>".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& step, int err);
  const std::string& path() const { return path_; }
  int error() const { return err_; }  ///< errno of the failure (ENOSPC for a full disk)

 private:
  std::string path_;
  int err_;
};

class OutputFile {
 public:
  enum class Mode {
    Create,   ///< new file via PATH.partial; PATH must not exist
    Replace,  ///< new file via PATH.partial; an existing PATH is replaced at commit()
    Append,   ///< append to PATH (created if missing)
  };
  /// Opens the output; throws OutputError naming PATH when it cannot, or std::runtime_error
  /// "<path>: exists (...)" for Mode::Create when PATH exists.
  explicit OutputFile(std::string path, Mode mode = Mode::Replace);
  ~OutputFile();  ///< without commit(): removes PATH.partial / truncates the append back
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view bytes);
  /// Formatted output into the same buffer; a failed write throws OutputError.
  std::ostream& stream() { return *os_; }
  /// Flushes and closes (Append: also fsync), then renames PATH.partial to PATH.
  void commit();
  /// Replace/Create: flushes and closes but keeps the bytes as PATH.partial (an interrupted
  /// output the user may look at); PATH is untouched.
  void closeAsPartial();
  bool committed() const { return committed_; }
  const std::string& path() const { return path_; }

 private:
  class Buffer;
  void abandon() noexcept;
  std::string path_, partial_;
  Mode mode_;
  int fd_ = -1;
  bool fault_ = false;  ///< the test hook sent this file to /dev/full
  bool committed_ = false;
  std::int64_t append_start_ = 0;  ///< Append: size of PATH before the first write
  std::unique_ptr<Buffer> buf_;
  std::unique_ptr<std::ostream> os_;
};

/// Moves the complete folder `partial` to `dir`. An existing `dir` is exchanged with it
/// atomically (renameat2 RENAME_EXCHANGE; else moved aside first) and then removed, so `dir`
/// is at every instant either the old or the new complete folder. Throws naming the folder.
void commitDirectory(const std::string& partial, const std::string& dir);

/// Writes `text` to path through an OutputFile (Replace or Create) and commits it.
void writeTextFile(const std::string& path, std::string_view text,
                   OutputFile::Mode mode = OutputFile::Mode::Replace);

}  // namespace gpeio::io
