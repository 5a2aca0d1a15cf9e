#include "mocapseg/outputs/formats.hpp"

#include "mocapseg/error.hpp"
#include "detail/xml_text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mocapseg {
namespace {

std::string fixed(double value, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

std::string to_json(const Result& r, const Options& o, const std::string& input, bool timing) {
    nlohmann::ordered_json j;
    j["input"] = input;
    j["frames"] = r.frames;
    j["fps"] = r.fps;
    j["clips"] = r.clips;
    j["parameters"] = {{"k", o.clip_length},          {"m", o.clusters},
                       {"variance", o.variance_kept}, {"sigma", o.sigma},
                       {"neighbours", o.neighbours},  {"median_window", o.median_window},
                       {"mode_window", o.mode_window}, {"min_segment", o.min_segment},
                       {"seed", o.seed},              {"restarts", o.restarts}};
    j["cuts"] = nlohmann::ordered_json::array();
    for (const Cut& c : r.cuts) j["cuts"].push_back({{"frame", c.frame}, {"time_s", c.time_s}});
    j["segments"] = nlohmann::ordered_json::array();
    for (const Segment& s : r.segments)
        j["segments"].push_back({{"start_frame", s.start_frame},
                                 {"end_frame", s.end_frame},
                                 {"start_s", s.start_s},
                                 {"end_s", s.end_s},
                                 {"label", s.label}});
    if (timing) {
        const StageTimes& t = r.times;
        j["timing_ms"] = {{"read", t.read},           {"features", t.features}, {"clip_pca", t.clip_pca},
                          {"graph", t.graph},         {"embedding", t.embedding}, {"kmeans", t.kmeans},
                          {"filters", t.filters},     {"total", t.total()}};
    }
    // File names need not be UTF-8, JSON must be: such bytes become U+FFFD rather than an exception.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string to_csv(const Result& r) {
    std::string out = "start_frame,end_frame,start_s,end_s,label\n";
    for (const Segment& s : r.segments)
        out += std::to_string(s.start_frame) + "," + std::to_string(s.end_frame) + "," + fixed(s.start_s, 4) + "," +
               fixed(s.end_s, 4) + "," + std::to_string(s.label) + "\n";
    return out;
}

std::string to_text(const Result& r, const std::string& input) {
    std::ostringstream out;
    out << input << ": " << r.frames << " frames at " << r.fps << " fps, " << r.clips << " clips, " << r.segments.size()
        << " segments\n";
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
        const Segment& s = r.segments[i];
        out << "  segment " << i + 1 << "  frames " << s.start_frame << "-" << s.end_frame << "  " << fixed(s.start_s, 2)
            << "-" << fixed(s.end_s, 2) << " s  label " << s.label << "\n";
    }
    return out.str();
}

namespace {

long long milliseconds(double seconds) { return std::llround(seconds * 1000.0); }

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    ::gmtime_r(&now, &utc);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return buffer;
}

// A file: URL of `path` made absolute, with every byte outside the unreserved set percent-encoded.
std::string file_url(const std::string& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    if (ec) absolute = path;
    std::string url = "file://";
    for (const char c : absolute.lexically_normal().generic_string()) {
        const auto byte = static_cast<unsigned char>(c);
        if (std::isalnum(byte) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
            url += c;
        } else {
            char escaped[4];
            std::snprintf(escaped, sizeof escaped, "%%%02X", byte);
            url += escaped;
        }
    }
    return url;
}

// ELAN only plays media whose MIME type it knows; motion files are linked as "unknown".
std::string mime_type(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    static const std::map<std::string, std::string> known = {
        {".mp4", "video/mp4"}, {".mpg", "video/mpeg"},     {".mpeg", "video/mpeg"},
        {".mov", "video/quicktime"}, {".wav", "audio/x-wav"}, {".xml", "text/xml"}};
    const auto found = known.find(extension);
    return found == known.end() ? "unknown" : found->second;
}

}  // namespace

std::string to_eaf(const Result& r, const std::string& media, const std::string& date) {
    // Adjacent segments share a boundary, so time slots are numbered by distinct time.
    std::map<long long, std::size_t> slots;
    for (const Segment& s : r.segments) {
        slots.emplace(milliseconds(s.start_s), 0);
        slots.emplace(milliseconds(s.end_s), 0);
    }
    std::size_t next_slot = 1;
    for (auto& slot : slots) slot.second = next_slot++;

    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<ANNOTATION_DOCUMENT AUTHOR=\"mocapseg\" DATE=\"" + xml::escape(date.empty() ? utc_now() : date) +
           "\" FORMAT=\"3.0\" VERSION=\"3.0\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
           "xsi:noNamespaceSchemaLocation=\"http://www.mpi.nl/tools/elan/EAFv3.0.xsd\">\n";
    out += "    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n";
    if (!media.empty())
        out += "        <MEDIA_DESCRIPTOR MEDIA_URL=\"" + xml::escape(file_url(media)) + "\" MIME_TYPE=\"" +
               mime_type(media) + "\" RELATIVE_MEDIA_URL=\"./" +
               xml::escape(std::filesystem::path(media).filename().string()) + "\"/>\n";
    out += "        <PROPERTY NAME=\"lastUsedAnnotationId\">" + std::to_string(r.segments.size()) + "</PROPERTY>\n";
    out += "    </HEADER>\n    <TIME_ORDER>\n";
    for (const auto& [ms, id] : slots)
        out += "        <TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(id) + "\" TIME_VALUE=\"" + std::to_string(ms) + "\"/>\n";
    out += "    </TIME_ORDER>\n    <TIER LINGUISTIC_TYPE_REF=\"default\" TIER_ID=\"mocapseg\">\n";
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
        const Segment& s = r.segments[i];
        out += "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" + std::to_string(i + 1) +
               "\" TIME_SLOT_REF1=\"ts" + std::to_string(slots.at(milliseconds(s.start_s))) + "\" TIME_SLOT_REF2=\"ts" +
               std::to_string(slots.at(milliseconds(s.end_s))) + "\">\n                <ANNOTATION_VALUE>label " +
               std::to_string(s.label) + "</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n";
    }
    out += "    </TIER>\n";
    out += "    <LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"default\" TIME_ALIGNABLE=\"true\"/>\n";
    out += "</ANNOTATION_DOCUMENT>\n";
    return out;
}

std::string to_labels(const Result& r) {
    std::string out;
    for (const Segment& s : r.segments)
        out += fixed(s.start_s, 6) + "\t" + fixed(s.end_s, 6) + "\tlabel " + std::to_string(s.label) + "\n";
    return out;
}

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

// The temporary files of live AtomicFiles, for remove_uncommitted_files(). Never destroyed, so that
// a thread that stops the program during static destruction still finds it.
struct TemporaryFiles {
    std::mutex mutex;
    std::set<std::string> paths;
};

TemporaryFiles& temporary_files() {
    static TemporaryFiles* const files = new TemporaryFiles;
    return *files;
}

void forget_temporary_file(const std::string& temp) noexcept {
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);
    files.paths.erase(temp);
}

}  // namespace

void remove_uncommitted_files() noexcept {
    TemporaryFiles& files = temporary_files();
    const std::lock_guard<std::mutex> lock(files.mutex);
    for (const std::string& temp : files.paths) ::unlink(temp.c_str());
    files.paths.clear();
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
    const std::filesystem::path target(path);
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
    : path_(std::move(other.path_)), temp_(std::exchange(other.temp_, {})), fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        discard();
        path_ = std::move(other.path_);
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
        std::remove(temp_.c_str());
        forget_temporary_file(temp_);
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
    // mkstemp creates the file 0600; an output file gets the permissions the umask allows.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(temp_.c_str(), 0666 & ~mask);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) throw Error(path_, system_error("cannot replace output file"));
    forget_temporary_file(temp_);
    temp_.clear();
}

}  // namespace mocapseg
