#include "ftwire/dataset/csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ftwire::dataset {

CsvWriter::~CsvWriter() { close(); }

void CsvWriter::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::optional<std::string> CsvWriter::write_all(const std::string& line) {
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return "samples csv '" + path_ + "': write failed: " + std::strerror(errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return std::nullopt;
}

std::optional<std::string> CsvWriter::open(const std::string& path, const std::vector<std::string>& header) {
  close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) return "samples csv '" + path + "': cannot create: " + std::strerror(errno);
  columns_ = header.size();
  rows_ = 0;
  std::string line;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) line += ',';
    line += header[i];
  }
  line += '\n';
  return write_all(line);
}

std::optional<std::string> CsvWriter::write(const std::vector<double>& row) {
  if (fd_ < 0) return "samples csv: not open";
  if (row.size() != columns_)
    return "samples csv '" + path_ + "': row of " + std::to_string(row.size()) + " values, the header has " +
           std::to_string(columns_);
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) line_ += ',';
    if (std::isnan(row[i])) {
      line_ += "nan";
      continue;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, row[i]);
    line_.append(buf, r.ptr);
  }
  line_ += '\n';
  if (auto e = write_all(line_)) return e;
  ++rows_;
  return std::nullopt;
}

std::optional<std::string> prepare_output_dir(const std::string& dir) {
  if (dir.empty()) return "--out: empty directory name";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "--out '" + dir + "': cannot create the directory: " + ec.message();
  if (!std::filesystem::is_directory(dir)) return "--out '" + dir + "': not a directory";
  if (std::filesystem::exists(std::filesystem::path(dir) / "samples.csv", ec))
    return "--out '" + dir + "': samples.csv exists already (a recording is never overwritten)";
  return std::nullopt;
}

}  // namespace ftwire::dataset
