#pragma once
// The settings of the whole pipeline: one option struct per stage, each with its own defaults and
// checks, composed in the order the stages run.
//
//   mocapseg::Options options;            // the documented defaults
//   options.kmeans.clusters = 6;          // m
//   options.filters.min_segment = 10;     // in clips
//   mocapseg::validate(options);          // throws mocapseg::OptionError naming the first bad field
//
// Every field is listed once, in its stage's fields(); Options::fields visits them all in order.
// That one list makes the JSON "parameters", the SVG report's subtitle, the command-line flags and
// their --help defaults:
//
//   mocapseg::Options::fields(options, [](auto& value, const mocapseg::OptionField& field) {
//       std::cout << "--" << field.flag << " " << value << "  " << field.help << "\n";
//   });
#include "mocapseg/result.hpp"
#include "mocapseg/stages/behaviours.hpp"
#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/graph.hpp"
#include "mocapseg/stages/kmeans.hpp"

#include <vector>

namespace mocapseg {

struct Options {
    ClipOptions clips;        // k
    PcaOptions pca;           // variance kept
    GraphOptions graph;       // sigma, K
    KMeansOptions kmeans;     // m (also the embedding's eigenvectors), restarts, seed
    FilterOptions filters;    // median, mode, minimum segment
    BehaviourOptions behaviours;  // how alike segments must be to share a behaviour

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        ClipOptions::fields(self.clips, visit);
        PcaOptions::fields(self.pca, visit);
        GraphOptions::fields(self.graph, visit);
        KMeansOptions::fields(self.kmeans, visit);
        FilterOptions::fields(self.filters, visit);
        BehaviourOptions::fields(self.behaviours, visit);
    }
};

/// Throws mocapseg::OptionError naming the first option that cannot work.
void validate(const Options& options);

/// Every field of `options` with its key, in the order of Options::fields.
std::vector<Parameter> parameters(const Options& options);

}  // namespace mocapseg
