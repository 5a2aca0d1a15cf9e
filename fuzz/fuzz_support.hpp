// SPDX-License-Identifier: MIT
#pragma once
// Shared by the harnesses: the fuzz input as a file that the path-based readers can open, and the
// rule that mocapseg::Error is the one expected way for bad input to fail. Anything else -- another
// exception type, a broken invariant, a sanitizer report, a leak or a hang -- is a bug, reported by
// aborting so that libFuzzer saves the input.
#include "invariants.hpp"

#include <mocapseg/error.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include <sys/mman.h>
#include <unistd.h>

namespace fuzz {

[[noreturn]] inline void bug(const std::string& what) {
    std::fprintf(stderr, "mocapseg fuzz: BUG: %s\n", what.c_str());
    std::abort();
}

inline void check(bool ok, const std::string& what) {
    if (!ok) bug(what);
}

/// Runs `body`; a mocapseg::Error is an accepted outcome, every other exception a bug.
template <typename Body>
void expect_only_mocapseg_errors(Body body) {
    try {
        body();
    } catch (const mocapseg::Error& e) {
        const std::string message = e.what();
        check(!message.empty(), "an Error with an empty message");
        check(message.find('\n') == std::string::npos, "an Error message of several lines: " + message);
        check(invariants::clean_text(message), "an Error message with control or non-UTF-8 bytes: " + message);
        // Quotes of the input are cut at ~80 characters, so no input makes a long message.
        check(message.size() < 2048, "an Error message of " + std::to_string(message.size()) + " bytes: " + message.substr(0, 300));
    } catch (const std::exception& e) {
        bug(std::string("an exception other than mocapseg::Error: ") + e.what());
    } catch (...) {
        bug("an exception that is not even a std::exception");
    }
}

inline void write_all(int fd, const std::uint8_t* data, std::size_t size) {
    for (std::size_t done = 0; done < size;) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n <= 0) bug("cannot write the fuzz input to a file");
        done += static_cast<std::size_t>(n);
    }
}

/// The input in an anonymous in-memory file, opened by path as /proc/self/fd/N; gone when destroyed.
class MemoryFile {
public:
    MemoryFile(const std::uint8_t* data, std::size_t size) : fd_(::memfd_create("mocapseg-fuzz", MFD_CLOEXEC)) {
        if (fd_ < 0) bug("memfd_create failed");
        write_all(fd_, data, size);
    }
    ~MemoryFile() { ::close(fd_); }
    MemoryFile(const MemoryFile&) = delete;
    MemoryFile& operator=(const MemoryFile&) = delete;

    std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

private:
    int fd_;
};

/// A folder for inputs that need a real name (the pipeline picks the reader by extension):
/// $MOCAPSEG_FUZZ_TMP if set (scripts/fuzz.sh points it into a folder it removes), else a fresh
/// folder under /dev/shm that is removed at exit.
inline const std::filesystem::path& scratch_folder() {
    struct Folder {
        std::filesystem::path path;
        bool owned = false;
        Folder() {
            if (const char* given = std::getenv("MOCAPSEG_FUZZ_TMP")) {
                path = given;
                std::filesystem::create_directories(path);
                return;
            }
            std::string pattern = "/dev/shm/mocapseg-fuzz-XXXXXX";
            if (!::mkdtemp(pattern.data())) bug("cannot create a scratch folder in /dev/shm");
            path = pattern;
            owned = true;
        }
        ~Folder() {
            std::error_code ignored;
            if (owned) std::filesystem::remove_all(path, ignored);
        }
    };
    static const Folder folder;
    return folder.path;
}

/// Writes the input to a file with `extension` (".amc") in the scratch folder, replacing the previous
/// input, and returns its path.
inline std::string named_file(const std::string& extension, const std::uint8_t* data, std::size_t size) {
    const std::string path = (scratch_folder() / ("input-" + std::to_string(::getpid()) + extension)).string();
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) bug("cannot create " + path);
    const bool ok = std::fwrite(data, 1, size, file) == size;
    if (std::fclose(file) != 0 || !ok) bug("cannot write " + path);
    return path;
}

}  // namespace fuzz
