// SPDX-License-Identifier: MIT
#include "mocapseg/outputs/output_plan.hpp"

#include "mocapseg/error.hpp"
#include "detail/text_scan.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include <sys/stat.h>
#include <unistd.h>

namespace mocapseg {
namespace {

namespace fs = std::filesystem;

// A path in a message: control and non-UTF-8 bytes as \xNN, as Error shows the file it names.
std::string name(const std::string& path) { return text::shown_path(path); }

std::string parent_of(const std::string& path) {
    const fs::path folder = fs::path(path).parent_path();
    return folder.empty() ? std::string(".") : folder.string();
}

// The absolute path of a file that need not exist, with the symlinks of its existing part resolved.
std::string resolved(const std::string& path) {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    if (ec) return path;
    const fs::path canonical = fs::weakly_canonical(absolute, ec);
    return (ec ? absolute.lexically_normal() : canonical).string();
}

void require_writable_folder(const std::string& output, const std::string& folder) {
    struct stat info {};
    if (::stat(folder.c_str(), &info) != 0)
        throw Error(output, "cannot write output: folder " + name(folder) + ": " + std::strerror(errno));
    if (!S_ISDIR(info.st_mode)) throw Error(output, "cannot write output: " + name(folder) + " is not a folder");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw Error(output, "cannot write output: folder " + name(folder) + ": " + std::strerror(errno));
}

}  // namespace

namespace {

// What makes two names one file: device and inode for a file that exists, else its resolved path.
struct FileKey {
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
    std::string path;
    bool operator<(const FileKey& o) const {
        return std::tie(exists, device, inode, path) < std::tie(o.exists, o.device, o.inode, o.path);
    }
};

FileKey key_of(const std::string& path, struct stat* info = nullptr) {
    struct stat own {};
    struct stat& s = info ? *info : own;
    if (::stat(path.c_str(), &s) == 0) return {true, s.st_dev, s.st_ino, {}};
    return {false, 0, 0, resolved(path)};
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) { return !(key_of(a) < key_of(b)) && !(key_of(b) < key_of(a)); }

void check_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    std::map<FileKey, const std::string*> read;
    for (const std::string& input : inputs) read.emplace(key_of(input), &input);
    std::map<FileKey, const std::string*> written;
    std::set<std::string> usable_folders;
    for (const std::string& output : outputs) {
        struct stat info {};
        const FileKey key = key_of(output, &info);
        if (key.exists && S_ISDIR(info.st_mode)) throw Error(output, "is a directory, expected an output file name");
        if (const auto input = read.find(key); input != read.end())
            throw Error(output, "is also an input (" + name(*input->second) + "); refusing to overwrite it, choose another output name");
        if (key.exists && !S_ISREG(info.st_mode)) continue;   // a device or pipe: written through, never replaced
        if (const auto [earlier, inserted] = written.emplace(key, &output); !inserted)
            throw Error(output, "would be written twice (also as " + name(*earlier->second) + "); choose distinct output names");
        const std::string folder = parent_of(output);
        if (usable_folders.insert(folder).second) require_writable_folder(output, folder);
    }
}

void check_output_directory(const std::string& directory) {
    std::error_code ec;
    fs::path folder = fs::absolute(directory, ec);
    if (ec) throw Error(directory, "cannot create output directory: " + ec.message());
    // The folder itself if it exists, else the nearest ancestor that does, which must take new folders.
    while (!fs::exists(fs::status(folder, ec)) && folder.has_parent_path() && folder.parent_path() != folder)
        folder = folder.parent_path();
    if (!fs::is_directory(folder, ec))
        throw Error(directory, "cannot create output directory: " + name(folder.string()) + " is not a folder");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw Error(directory, "cannot create output directory: " + name(folder.string()) + ": " + std::strerror(errno));
}

FileStamp stamp_of(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) throw Error(path, std::string("cannot read file: ") + std::strerror(errno));
    FileStamp stamp;
    stamp.device = static_cast<unsigned long long>(info.st_dev);
    stamp.inode = static_cast<unsigned long long>(info.st_ino);
    stamp.size = static_cast<long long>(info.st_size);
    stamp.modified_ns = static_cast<long long>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    stamp.regular = S_ISREG(info.st_mode);
    return stamp;
}

void OutputSet::add(const std::string& path, const std::string& content) {
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode)) {
        devices_.emplace_back(path, content);
        return;
    }
    AtomicFile file(path);
    file.write(content);
    add(std::move(file));
}

void OutputSet::add(AtomicFile file) {
    file.close();   // flushed and synced: a full disk shows here, before anything is renamed
    files_.push_back(std::move(file));
}

void OutputSet::commit() {
    std::vector<std::string> created;   // targets that did not exist before this commit
    for (AtomicFile& file : files_) {
        const bool existed = ::access(file.path().c_str(), F_OK) == 0;
        try {
            file.commit();
        } catch (const Error&) {
            for (const std::string& path : created) ::unlink(path.c_str());
            throw;
        }
        if (!existed) created.push_back(file.path());
    }
    files_.clear();
    for (const auto& [path, content] : devices_) write_file_atomically(path, content);
    devices_.clear();
}

}  // namespace mocapseg
