// SPDX-License-Identifier: MIT
// The segmentation options as flags, from the one field list: registered for every command that runs
// the pipeline, which method they select, and the library's option names spelt as flags in messages.
#include "commands.hpp"
#include "number_checks.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>

namespace cli {

namespace {

// The --help group of a field that only one method uses.
std::string method_group(mocapseg::Method method) {
    return method == mocapseg::Method::paper ? "Options of the paper method (any of them selects --method paper)"
                                             : "Options of the kernel method (the default)";
}

}  // namespace

void add_pipeline_options(CLI::App& app, mocapseg::Options& o, mocapseg::InputOptions& input) {
    const std::map<std::string, mocapseg::Method> methods{{"kernel", mocapseg::Method::kernel}, {"paper", mocapseg::Method::paper}};
    std::string paper_flags;   // from the one field list, so that --help names every one
    mocapseg::Options::fields(o, [&paper_flags](const auto&, const mocapseg::OptionField& field) {
        if (mocapseg::method_of(field) == mocapseg::Method::paper)
            paper_flags += (paper_flags.empty() ? "--" : ", --") + std::string(field.flag);
    });
    app.add_option("--method", o.method,
                   "kernel: kernel change points, durations in seconds (the default); paper: Hu et al. exactly as "
                   "published, also chosen by any option of its own (" + paper_flags + "). An option of the "
                   "method not chosen is a usage error")
        ->transform(CLI::CheckedTransformer(methods))->default_str(mocapseg::method_name(o.method));
    // One flag per field of the options' one list; validate() checks the values (exit 2 if one cannot work).
    mocapseg::Options::fields(o, [&app](auto& value, const mocapseg::OptionField& field) {
        const std::string rule = *field.rule ? std::string(" (") + field.rule + ")" : "";
        CLI::Option* option = app.add_option(std::string("--") + field.flag, value, field.help + rule)->capture_default_str();
        if (const std::optional<mocapseg::Method> method = mocapseg::method_of(field)) option->group(method_group(*method));
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_integral_v<T>) option->check(whole_number<T>());
    });
    app.add_option("--fps", input.fps, "frame rate override (AMC default 120, BVH from Frame Time); FBX/glTF/Collada are sampled at it")
        ->check(a_number)->check(CLI::Range(mocapseg::min_fps_override, mocapseg::max_fps_override));
    app.add_option("--animation", input.animation, "the animation of an FBX/glTF/Collada scene, NAME or INDEX (default: the only one)");
    app.add_option("--asf", input.asf, "ASF skeleton for AMC input (default: SS.asf beside SS_TT.amc)");
    app.add_option("--joint-map", input.joint_map, "BVH joint map file: lines 'feature_joint bvh_joint'");
    // One argument (a list spread over several would swallow the input files after it), split at
    // commas and spaces, so "lfemur,rfemur" and "lfemur rfemur" are the same list.
    app.add_option_function<std::string>("--joints", [&input](std::string list) {
        std::replace(list.begin(), list.end(), ',', ' ');
        std::istringstream words(list);
        input.joints.assign(std::istream_iterator<std::string>(words), std::istream_iterator<std::string>());
        if (input.joints.empty()) throw CLI::ValidationError("--joints", "expected at least one joint name");
    }, "feature joints, comma- or space-separated in one argument (default: the paper's 14)")->type_name("JOINT,JOINT,...");
}

void choose_method(const CLI::App& app, mocapseg::Options& options) {
    const std::optional<mocapseg::Method> chosen =
        app.get_option("--method")->count() > 0 ? std::optional(options.method) : std::nullopt;
    options.method = mocapseg::method_for(chosen, [&app](const mocapseg::OptionField& field) {
        return app.get_option(std::string("--") + field.flag)->count() > 0;
    });
}

std::string with_flags(const std::string& message) {
    static const std::string mark = "option '";
    std::string out;
    std::size_t from = 0;
    for (std::size_t at; (at = message.find(mark, from)) != std::string::npos;) {
        const std::size_t name = at + mark.size();
        const std::size_t end = message.find('\'', name);
        if (end == std::string::npos) break;
        std::string flag = message.substr(name, end - name);
        std::replace(flag.begin(), flag.end(), '_', '-');   // asf, joint_map, force: flag = key
        const mocapseg::Options options;
        mocapseg::Options::fields(options, [&](const auto&, const mocapseg::OptionField& field) {
            if (message.compare(name, end - name, field.key) == 0) flag = field.flag;
        });
        out += message.substr(from, at - from) + "--" + flag;
        from = end + 1;
    }
    return out + message.substr(from);
}

}  // namespace cli
