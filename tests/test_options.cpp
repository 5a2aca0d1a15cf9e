// SPDX-License-Identifier: MIT
// The options of the two methods: which fields each method alone uses, an option of the method not
// chosen is an error rather than silently ignored (unless the caller asks for it to be ignored), and
// options given by name select their method. Every field is taken from the one field list.
#include <mocapseg/pipeline/options.hpp>

#include <catch2/catch.hpp>

#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using Catch::Contains;
using mocapseg::Method;
using mocapseg::OptionField;
using mocapseg::Options;

// A value `field` allows that differs from `current`: its largest, else its smallest, else one more.
template <class T>
T other_allowed_value(const OptionField& field, T current) {
    if (!field.checked) return static_cast<T>(current + 1);
    if (static_cast<T>(field.max) != current) return static_cast<T>(field.max);
    if (!field.min_exclusive) return static_cast<T>(field.min);
    return static_cast<T>((field.min + field.max) / 2);
}

// `options` with the field `key` set to another value it allows.
Options with_other_value(Options options, const std::string& key) {
    Options::fields(options, [&key](auto& value, const OptionField& field) {
        if (field.key == key) value = other_allowed_value(field, value);
    });
    return options;
}

Options of_method(Method method) {
    Options options;
    options.method = method;
    return options;
}

std::vector<OptionField> all_fields() {
    std::vector<OptionField> fields;
    const Options defaults;
    Options::fields(defaults, [&fields](const auto&, const OptionField& field) { fields.push_back(field); });
    return fields;
}

std::set<std::string> keys_of(std::optional<Method> method) {
    std::set<std::string> keys;
    for (const OptionField& field : all_fields())
        if (mocapseg::method_of(field) == method) keys.insert(field.key);
    return keys;
}

}  // namespace

TEST_CASE("the paper method alone uses k, m, sigma, K, the k-means and the filters, and both use variance and behaviours") {
    // The flags the paper gives (Hu et al.), as the issue lists them: independent of Options::method_fields.
    CHECK(keys_of(Method::paper) == std::set<std::string>{"k", "m", "sigma", "neighbours", "restarts", "seed",
                                                         "max_iterations", "median_window", "mode_window", "min_segment"});
    CHECK(keys_of(std::nullopt) == std::set<std::string>{"variance", "behaviour_motion_scale", "behaviour_pose_scale",
                                                        "behaviour_cross_threshold", "behaviour_trim_s"});
    // Every other field is the kernel method's, and every field is someone's.
    CHECK(keys_of(Method::kernel).count("penalty_s") == 1);
    CHECK(keys_of(Method::kernel).count("clip_duration_s") == 1);
    CHECK(keys_of(Method::paper).size() + keys_of(Method::kernel).size() + keys_of(std::nullopt).size() == all_fields().size());
}

TEST_CASE("an option of the method not chosen, away from its default, is an OptionError naming it and its method") {
    int checked = 0;
    for (const OptionField& field : all_fields()) {
        const std::optional<Method> owner = mocapseg::method_of(field);
        if (!owner) continue;
        const Method other = *owner == Method::paper ? Method::kernel : Method::paper;
        INFO(field.key);
        // On its own method the value is one that works.
        CHECK_NOTHROW(mocapseg::validate(with_other_value(of_method(*owner), field.key)));
        const Options wrong = with_other_value(of_method(other), field.key);
        CHECK_THROWS_AS(mocapseg::validate(wrong), mocapseg::OptionError);
        CHECK_THROWS_WITH(mocapseg::validate(wrong), Contains("option '" + std::string(field.key) + "'") &&
                                                         Contains(std::string("belongs to the ") +
                                                                  mocapseg::method_name(*owner) + " method"));
        // Asked to, validate() leaves it alone: the method does not use it.
        CHECK_NOTHROW(mocapseg::validate(wrong, mocapseg::OtherMethodOptions::ignore));
        ++checked;
    }
    CHECK(checked >= 22);   // 10 fields of the paper method, 12 (so far) of the kernel method
    // At its default an option of the other method changes nothing, so it is no error.
    CHECK_NOTHROW(mocapseg::validate(of_method(Method::paper)));
    CHECK_NOTHROW(mocapseg::validate(of_method(Method::kernel)));
}

TEST_CASE("an option both methods use may be set with either method") {
    for (const OptionField& field : all_fields()) {
        if (mocapseg::method_of(field)) continue;
        INFO(field.key);
        CHECK_NOTHROW(mocapseg::validate(with_other_value(of_method(Method::paper), field.key)));
        CHECK_NOTHROW(mocapseg::validate(with_other_value(of_method(Method::kernel), field.key)));
    }
}

TEST_CASE("asked to ignore the other method's options, validate() still checks the chosen method's values") {
    Options o = of_method(Method::kernel);
    o.change_points.penalty = -1;
    o.kmeans.clusters = 6;
    CHECK_THROWS_WITH(mocapseg::validate(o, mocapseg::OtherMethodOptions::ignore),
                      "invalid option 'penalty_s' (penalty): must be positive, at most 1e6 seconds, got -1");
    // The other method's values are not checked either: that method does not run.
    o.change_points.penalty = 1;
    o.kmeans.clusters = 0;
    CHECK_NOTHROW(mocapseg::validate(o, mocapseg::OtherMethodOptions::ignore));
}

TEST_CASE("options set by name select their method, and options of the other method are refused") {
    const auto set = [](std::set<std::string> keys) {
        return [keys](const OptionField& field) { return keys.count(field.key) > 0; };
    };
    for (const OptionField& field : all_fields()) {
        const std::optional<Method> owner = mocapseg::method_of(field);
        INFO(field.key);
        if (!owner) {   // selects nothing: the default, or what was chosen
            CHECK(mocapseg::method_for(std::nullopt, set({field.key})) == Method::kernel);
            CHECK(mocapseg::method_for(Method::paper, set({field.key})) == Method::paper);
            continue;
        }
        const Method other = *owner == Method::paper ? Method::kernel : Method::paper;
        CHECK(mocapseg::method_for(std::nullopt, set({field.key, "variance"})) == *owner);
        CHECK(mocapseg::method_for(*owner, set({field.key})) == *owner);
        CHECK_THROWS_WITH(mocapseg::method_for(other, set({field.key})),
                          Contains("option '" + std::string(field.key) + "' belongs to the " +
                                   mocapseg::method_name(*owner) + " method, not to the " + mocapseg::method_name(other) +
                                   " method chosen by option 'method'"));
    }
    CHECK(mocapseg::method_for(std::nullopt, set({})) == Method::kernel);
    CHECK_THROWS_WITH(mocapseg::method_for(std::nullopt, set({"k", "penalty_s"})),
                      "option 'k' belongs to the paper method and option 'penalty_s' to the kernel method: give the "
                      "options of one method");
}
