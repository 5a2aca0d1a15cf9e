#include "mocapseg/pipeline/options.hpp"

#include <type_traits>

namespace mocapseg {

void validate(const Options& options) { check_fields(options); }

std::vector<Parameter> parameters(const Options& options) {
    std::vector<Parameter> list;
    Options::fields(options, [&list](const auto& value, const OptionField& field) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_floating_point_v<T>) list.push_back({field.key, static_cast<double>(value)});
        else if constexpr (std::is_unsigned_v<T>) list.push_back({field.key, static_cast<unsigned long long>(value)});
        else list.push_back({field.key, static_cast<long long>(value)});
    });
    return list;
}

}  // namespace mocapseg
