#include "io/AtomicFile.h"

#include "core/Error.h"

namespace dembreak {

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) throw InputError("error while writing " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

AtomicStream::AtomicStream(std::filesystem::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".part"), out_(tmp_, std::ios::binary | std::ios::trunc) {
  if (!out_) throw InputError("cannot write " + tmp_.string());
}

// An uncommitted stream (a failed run) stays as "<path>.part", so a partial file can never be
// mistaken for a complete one.
AtomicStream::~AtomicStream() = default;

void AtomicStream::commit() {
  if (committed_) return;
  committed_ = true;
  out_.close();
  std::filesystem::rename(tmp_, path_);
}

}  // namespace dembreak
