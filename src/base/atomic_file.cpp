// SPDX-License-Identifier: MIT
#include "mocapseg/base/atomic_file.hpp"

#include "mocapseg/error.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mocapseg {
namespace {

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

namespace {

// Writes all of `content` to `fd`; false (errno set) on failure.
bool write_all(int fd, std::string_view content) {
    for (std::size_t written = 0; written < content.size();) {
        const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            return false;
        }
        written += static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    std::error_code ec;
    const fs::file_status status = fs::status(target, ec);
    if (fs::exists(status) && !fs::is_regular_file(status)) {
        // A device or pipe (/dev/stdout, /dev/full) cannot be replaced by a rename: write through it.
        if (fs::is_directory(status)) throw Error(path, "is a directory, expected an output file name");
        const int fd = ::open(path.c_str(), O_WRONLY);
        if (fd < 0) throw Error(path, system_error("cannot open output"));
        const bool ok = write_all(fd, content);
        const std::string failure = ok ? std::string() : system_error("cannot write output");
        ::close(fd);
        if (!ok) throw Error(path, failure);
        return;
    }
    AtomicFile file(path);
    file.write(content);
    file.commit();
}

namespace {

// Large enough that a piece-by-piece writer makes few system calls.
constexpr std::size_t atomic_file_buffer = std::size_t{1} << 20;

// The temporary files of live AtomicFiles and the live TemporaryFolders, for
// remove_uncommitted_files(). Never destroyed, so that a thread that stops the program during static
// destruction still finds it.
struct TemporaryFiles {
    std::mutex mutex;
    std::set<std::string> paths;
    std::set<std::string> folders;
};

TemporaryFiles& temporary_files() {
    static TemporaryFiles* const files = new TemporaryFiles;
    return *files;
}

}  // namespace

void remove_uncommitted_files() noexcept {
    static std::atomic<bool> done{false};
    if (done.exchange(true)) return;   // a second call would lock the mutex its thread holds
    TemporaryFiles& files = temporary_files();
    // Never unlocked: the program ends next, and until it does, no other thread may create a
    // temporary file (it would be left behind) or rename one that is gone (an error, and an exit
    // status other than the signal's). They wait for the end instead.
    files.mutex.lock();
    for (const std::string& temp : files.paths) ::unlink(temp.c_str());
    for (const std::string& folder : files.folders) {
        try {   // remove_all may allocate; the signal's exit status must not become an abort
            std::error_code ignored;
            std::filesystem::remove_all(folder, ignored);
        } catch (...) {
        }
    }
}

TemporaryFolder::TemporaryFolder(const std::string& prefix, const std::filesystem::path& parent) {
    const std::filesystem::path folder = parent.empty() ? std::filesystem::temp_directory_path() : parent;
    std::string pattern = (folder / (prefix + "XXXXXX")).string();
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);  // so no folder exists unregistered
    if (!::mkdtemp(pattern.data())) throw Error(folder.string(), system_error("cannot make a temporary folder"));
    files.folders.insert(pattern);
    path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);  // removed and forgotten together
    try {   // remove_all and the path's string may allocate; a destructor must not throw
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
        files.folders.erase(path_.string());
    } catch (...) {
    }
}

namespace {

// `path` with the symbolic links of its last part followed (a dangling link: where it leads), so that
// a rename replaces the file the link leads to rather than the link itself.
std::filesystem::path followed_links(const std::string& path) {
    namespace fs = std::filesystem;
    fs::path target(path);
    std::error_code ec;
    for (int hops = 0; fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
        if (hops == 40) throw Error(path, "too many levels of symbolic links");   // the kernel's own limit
        const fs::path next = fs::read_symlink(target, ec);
        if (ec) throw Error(path, "cannot read symbolic link: " + ec.message());
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
    return target;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
    const std::filesystem::path target = followed_links(path);
    target_ = target.string();
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    std::string temp = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);  // so no file exists unregistered
    fd_ = ::mkstemp(temp.data());
    if (fd_ < 0) throw Error(path, system_error("cannot create output file"));
    files.paths.insert(temp);
    temp_ = std::move(temp);
}

AtomicFile::~AtomicFile() { discard(); }

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)), target_(std::move(other.target_)), temp_(std::exchange(other.temp_, {})),
      fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        discard();
        path_ = std::move(other.path_);
        target_ = std::move(other.target_);
        temp_ = std::exchange(other.temp_, {});
        fd_ = std::exchange(other.fd_, -1);
        buffer_ = std::move(other.buffer_);
    }
    return *this;
}

void AtomicFile::discard() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temp_.empty()) {
        TemporaryFiles& files = temporary_files();
        const std::lock_guard<std::mutex> lock(files.mutex);  // removed and forgotten together
        std::remove(temp_.c_str());
        files.paths.erase(temp_);
    }
    temp_.clear();
}

void AtomicFile::write(std::string_view data) {
    if (fd_ < 0) throw Error(path_, "cannot write output file: it is already closed");
    if (buffer_.size() + data.size() > atomic_file_buffer) flush();
    if (data.size() >= atomic_file_buffer) {
        if (!write_all(fd_, data)) throw Error(path_, system_error("cannot write output file"));
    } else {
        buffer_.append(data);
    }
}

void AtomicFile::flush() {
    if (!write_all(fd_, buffer_)) throw Error(path_, system_error("cannot write output file"));
    buffer_.clear();
}

void AtomicFile::close() {
    if (fd_ < 0) return;
    flush();
    if (::fsync(fd_) != 0) throw Error(path_, system_error("cannot write output file"));
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) throw Error(path_, system_error("cannot write output file"));
}

void AtomicFile::commit() {
    if (temp_.empty()) throw Error(path_, "cannot replace output file: it is already committed");
    close();
    // mkstemp creates the file 0600. A file replaced keeps its permissions (a private 0600 result
    // stays private); a new one gets those the umask allows.
    struct stat existing {};
    if (::stat(target_.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) {
        ::chmod(temp_.c_str(), existing.st_mode & 07777);
    } else {
        const mode_t mask = ::umask(0);
        ::umask(mask);
        ::chmod(temp_.c_str(), 0666 & ~mask);
    }
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);  // renamed and forgotten together
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) throw Error(path_, system_error("cannot replace output file"));
    files.paths.erase(temp_);
    temp_.clear();
}

}  // namespace mocapseg
