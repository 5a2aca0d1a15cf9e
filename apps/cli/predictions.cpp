// SPDX-License-Identifier: MIT
#include "predictions.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/eval/truth.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cli {
namespace {

// The cut frames of a result: numbers, or objects with a "frame" (as mocapseg-cli writes them).
std::vector<long> cuts_from_json(const nlohmann::json& cuts, const std::string& where) {
    if (!cuts.is_array()) throw mocapseg::Error(where, "expected \"cuts\" to be a list of frame numbers");
    std::vector<long> frames;
    for (std::size_t i = 0; i < cuts.size(); ++i) {
        const nlohmann::json& cut = cuts[i].is_object() && cuts[i].contains("frame") ? cuts[i]["frame"] : cuts[i];
        if (!cut.is_number_integer() || cut.get<long>() < 1)
            throw mocapseg::Error(where, "cut " + std::to_string(i + 1) + " is not a frame number >= 1 (nor an "
                                         "object with one as \"frame\")");
        frames.push_back(cut.get<long>());
    }
    return frames;
}

// A result of mocapseg-cli, or of another tool with as little as {"cuts": [frames]}: "frames" and
// "fps" are optional (then `defaults`), "segments" only serve frame accuracy.
mocapseg::Prediction prediction_from_json(const nlohmann::json& j, const std::string& where, const ResultDefaults& defaults) {
    if (!j.is_object() || !j.contains("cuts"))
        throw mocapseg::Error(where, "expected a mocapseg result or an object with \"cuts\": [frames], found " +
                                     std::string(j.is_object() ? "no \"cuts\"" : j.type_name()));
    mocapseg::Prediction p;
    p.cuts = cuts_from_json(j["cuts"], where);
    p.frames = j.value("frames", defaults.frames);
    p.fps = j.value("fps", defaults.fps);
    for (const auto& s : j.value("segments", nlohmann::json::array())) {
        mocapseg::Segment segment;
        segment.start_frame = s.at("start_frame").get<long>();
        segment.end_frame = s.at("end_frame").get<long>();
        // "cluster" of the paper method; results of mocapseg before 0.2 call it "label".
        segment.cluster = s.value("cluster", s.value("label", -1));
        p.segments.push_back(segment);
    }
    if (p.frames < 0 || !(p.fps > 0)) throw mocapseg::Error(where, "expected \"frames\" >= 0 and \"fps\" > 0");
    return p;
}

// A plain text list of cut frames: whole numbers separated by spaces, commas or line breaks; `#`
// starts a comment.
mocapseg::Prediction prediction_from_text(std::istream& in, const std::string& file, const ResultDefaults& defaults) {
    mocapseg::Prediction p;
    p.frames = defaults.frames;
    p.fps = defaults.fps;
    std::string line;
    for (long number = 1; std::getline(in, line); ++number) {
        line = line.substr(0, line.find('#'));
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream words(line);
        for (std::string word; words >> word;) {
            long frame = 0;
            const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), frame);
            if (error != std::errc() || end != word.data() + word.size() || frame < 1)
                throw mocapseg::Error(file, number, "expected cut frame numbers >= 1 (a mocapseg result, JSON with "
                                                    "\"cuts\", or a text list of frames), found '" + word + "'");
            p.cuts.push_back(frame);
        }
    }
    return p;
}

}  // namespace

void read_results(const std::string& file, Predictions& predictions, Origins& origins, std::vector<std::string>& failures,
                  const ResultDefaults& defaults) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw mocapseg::Error(file, "is a directory; expected a result file or a motion file (.amc, .bvh)");
    std::ifstream in(file);
    if (!in) throw mocapseg::Error(file, "cannot open result file");
    char first = 0;
    while (in.get(first) && std::isspace(static_cast<unsigned char>(first))) {}
    in.clear();
    in.seekg(0);
    if (first != '{' && first != '[') {
        origins.add(mocapseg::trial_name(file), file);
        predictions[mocapseg::trial_name(file)] = prediction_from_text(in, file, defaults);
        return;
    }
    try {
        const nlohmann::json document = nlohmann::json::parse(in);
        const auto add = [&](const nlohmann::json& result, const std::string& where) {
            const std::string input = result.is_object() && result.contains("input") && result["input"].is_string()
                                          ? result["input"].get<std::string>()
                                          : file;
            if (result.is_object() && result.contains("error") && !result.contains("cuts")) {
                const nlohmann::json& error = result["error"];
                failures.push_back(where + ": " + input + " failed: " + (error.is_string() ? error.get<std::string>() : error.dump()));
                return;
            }
            origins.add(mocapseg::trial_name(input), where + (input != file ? " (" + input + ")" : ""));
            predictions[mocapseg::trial_name(input)] = prediction_from_json(result, where, defaults);
        };
        if (document.is_array() && !document.empty() && !document.front().is_number())
            for (std::size_t i = 0; i < document.size(); ++i) add(document[i], file + " result " + std::to_string(i + 1));
        else if (document.is_array())
            add(nlohmann::json{{"cuts", document}}, file);
        else
            add(document, file);
    } catch (const nlohmann::json::parse_error& e) {
        throw mocapseg::Error(file, "not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception& e) {
        throw mocapseg::Error(file, "a segment lacks start_frame, end_frame or label, or one is not a number");
    }
}

}  // namespace cli
