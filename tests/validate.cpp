// SPDX-License-Identifier: MIT
// `make validate`: validation that cannot fool itself, on the four development recordings.
//
// 1. Leave-one-recording-out: every candidate (the kernel method over a grid of penalty, pose weight
//    and pose bandwidth or placement separation, and the paper's method with its defaults) is scored on three recordings and
//    the choice is scored on the fourth. The choice rule is the one that set the defaults: the
//    candidate whose worst score (mean F1 at 0.5 s + mean A over the three) at 0.75x, 1x and 1.25x
//    its penalty (the paper's: its sigma) is highest, ties to the middle of the grid.
// 2. Sensitivity: each default of the kernel method x0.75 and x1.25 on its own; mean F1 at 0.5 s may
//    fall by at most 0.05.
// 3. Derived sets (tests/derived_sets.hpp): trimmed takes, shortened behaviours, splice controls,
//    subtle changes and their 30 fps versions, the recordings and their takes trimmed to 1.5 s played
//    at 0.8 and 1.25 times their speed, scored with the defaults, and in the sensitivity table
//    too; and two more leave-one-out tables in which the held-out recording's derived takes are held
//    out with it: (d) the penalty, (e) the take-edge stage's shortest piece and contrast and (f) the
//    interruption stage's flank (the only defaults chosen with these sets), each among the candidates
//    whose cuts on the four recordings are the same at 120, 60 and 30 fps. Reported, not yet targets.
// Prints the in-sample, the three leave-one-out, the derived and the sensitivity tables; exits 1 if a target of
// issue 11 is missed (leave-one-out mean A >= 0.95 and F1 >= 0.90 in (a) to (f), sensitivity drop <= 0.05), 0
// otherwise, 77 (skipped) without data.
#include "derived_sets.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <cmath>
#include <cstdio>
#include <type_traits>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace {

const std::string cmu = MOCAPSEG_CMU_DATA, exercise = MOCAPSEG_EXERCISE_DATA;
const std::vector<std::string> trials{"86_01", "86_09", "13_29", "14_14"};

struct Recording {
    std::string trial;
    Eigen::MatrixXd features;
    mocapseg::TrialTruth truth;
};

struct Score {
    double accuracy = 0, f1 = 0;
};
using Scores = std::map<std::string, Score>;   // trial -> score

std::vector<Recording> recordings_of(const std::vector<derived::Take>& development) {
    std::vector<Recording> recordings;
    for (const derived::Take& take : development) recordings.push_back({take.name, derived::features(take), take.truth});
    return recordings;
}

Scores score(const std::vector<Recording>& recordings, const mocapseg::Options& options) {
    Scores s;
    for (const Recording& r : recordings) {
        const mocapseg::TrialMetrics m =
            mocapseg::evaluate_trial(mocapseg::to_prediction(mocapseg::segment(r.features, 120.0, options)), r.truth);
        s[r.trial] = {m.accuracy, m.tolerant.f1};
    }
    return s;
}

double mean(const Scores& s, const std::vector<std::string>& of, double Score::*metric) {
    double sum = 0;
    for (const std::string& t : of) sum += s.at(t).*metric;
    return sum / static_cast<double>(of.size());
}

void print_row(const char* name, const Scores& s) {
    std::printf("| %-34s |", name);
    for (const std::string& t : trials) std::printf(" %.3f / %.3f |", s.at(t).accuracy, s.at(t).f1);
    std::printf(" %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |\n", mean(s, {"86_01", "86_09"}, &Score::accuracy),
                mean(s, {"86_01", "86_09"}, &Score::f1), mean(s, {"13_29", "14_14"}, &Score::accuracy),
                mean(s, {"13_29", "14_14"}, &Score::f1), mean(s, trials, &Score::accuracy), mean(s, trials, &Score::f1));
}

void print_header(const char* first) {
    std::printf("| %-34s | 86_01 A / F1 | 86_09 A / F1 | 13_29 A / F1 | 14_14 A / F1 | 86 mean | exercise mean | mean |\n", first);
    std::printf("|---|---|---|---|---|---|---|---|\n");
}

// "1.25", "0.45": a value as a person writes it.
std::string as_written(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// The rule that set the defaults: the candidate (0 .. count - 1) whose worst value_at(candidate, factor)
// over the factors 0.75, 1 and 1.25 of its tuned value is highest, then the highest sum; ties to the
// middle of the list.
std::size_t robust_choice(std::size_t count, const std::function<double(std::size_t, double)>& value_at) {
    std::pair<double, double> best{-1e9, -1e9};
    std::vector<std::size_t> tied;
    for (std::size_t c = 0; c < count; ++c) {
        double worst = 1e9, sum = 0;
        for (const double f : {0.75, 1.0, 1.25}) {
            const double v = value_at(c, f);
            worst = std::min(worst, v);
            sum += v;
        }
        const std::pair<double, double> r{std::round(worst * 1e9) / 1e9, std::round(sum * 1e9) / 1e9};
        if (r > best) tied.clear(), best = r;
        if (r == best) tied.push_back(c);
    }
    return tied[tied.size() / 2];
}

struct Candidate {
    std::string name;
    mocapseg::Options options;
    std::function<void(mocapseg::Options&, double)> scale;   // the tuned value x factor
};

}  // namespace

int main() {
    if (!derived::development_available(cmu, exercise)) {
        std::printf("skipped: development data not found at %s and %s\n", cmu.c_str(), exercise.c_str());
        return 77;
    }
    const std::vector<derived::Take> development = derived::load_development(cmu, exercise);
    const std::vector<Recording> recordings = recordings_of(development);
    std::map<std::string, Scores> memo;
    const auto scores_of = [&](const std::string& key, const mocapseg::Options& o) -> const Scores& {
        auto found = memo.find(key);
        if (found == memo.end()) found = memo.emplace(key, score(recordings, o)).first;
        return found->second;
    };

    const mocapseg::Options defaults;
    std::printf("In-sample, defaults (A / F1 at 0.5 s)\n\n");
    print_header("method");
    print_row("kernel (default)", scores_of("kernel default", defaults));
    mocapseg::Options paper = defaults;
    paper.method = mocapseg::Method::paper;
    print_row("paper (--method paper)", scores_of("paper default", paper));

    const auto value = [](const Scores& s, const std::vector<std::string>& on) {
        return mean(s, on, &Score::f1) + mean(s, on, &Score::accuracy);
    };
    // Leave-one-out over `candidates`; returns the held-out scores.
    const auto leave_one_out = [&](const std::vector<Candidate>& candidates, const char* title) {
        const auto choose = [&](const std::vector<std::string>& on) {
            return robust_choice(candidates.size(), [&](std::size_t c, double f) {
                mocapseg::Options o = candidates[c].options;
                candidates[c].scale(o, f);
                return value(scores_of(candidates[c].name + " x" + std::to_string(f), o), on);
            });
        };
        std::printf("\nLeave-one-recording-out, %s (%zu candidates)\n\n", title, candidates.size());
        std::printf("| held out | chosen on the other three | A | F1 at 0.5 s |\n|---|---|---|---|\n");
        Scores held_out;
        for (const std::string& held : trials) {
            std::vector<std::string> others;
            for (const std::string& t : trials)
                if (t != held) others.push_back(t);
            const Candidate& c = candidates[choose(others)];
            held_out[held] = scores_of(c.name + " x" + std::to_string(1.0), c.options).at(held);
            std::printf("| %s | %s | %.3f | %.3f |\n", held.c_str(), c.name.c_str(), held_out[held].accuracy, held_out[held].f1);
        }
        std::printf("| 86 mean | | %.3f | %.3f |\n", mean(held_out, {"86_01", "86_09"}, &Score::accuracy),
                    mean(held_out, {"86_01", "86_09"}, &Score::f1));
        std::printf("| exercise mean | | %.3f | %.3f |\n", mean(held_out, {"13_29", "14_14"}, &Score::accuracy),
                    mean(held_out, {"13_29", "14_14"}, &Score::f1));
        std::printf("| **mean** | | **%.3f** | **%.3f** |\n", mean(held_out, trials, &Score::accuracy), mean(held_out, trials, &Score::f1));
        std::printf("(the same rule on all four chooses: %s)\n", candidates[choose(trials)].name.c_str());
        return held_out;
    };
    const auto kernel_candidate = [&](double penalty, double weight, double bandwidth) {
        mocapseg::Options o = defaults;
        o.kernel.pose_weight = weight;
        o.kernel.pose_bandwidth = bandwidth;
        o.change_points.penalty = penalty;
        char name[96];
        std::snprintf(name, sizeof name, "kernel penalty %g w %g h %g", penalty, weight, bandwidth);
        return Candidate{name, o, [](mocapseg::Options& x, double f) { x.change_points.penalty *= f; }};
    };
    const std::vector<double> penalties{0.75, 0.875, 1.0, 1.0625, 1.125, 1.1875, 1.25, 1.3125, 1.375, 1.5, 1.625, 1.75, 2.0};
    // (a) The search's one count parameter, the kernel's shape at its defaults.
    std::vector<Candidate> by_penalty;
    for (const double penalty : penalties)
        by_penalty.push_back(kernel_candidate(penalty, defaults.kernel.pose_weight, defaults.kernel.pose_bandwidth));
    const Scores a = leave_one_out(by_penalty, "(a) the penalty chosen, kernel shape fixed");
    // (b) Penalty, pose weight and pose bandwidth together, and the paper's method as one more candidate.
    std::vector<Candidate> joint;
    for (const double weight : {1.0, 2.0, 3.0, 5.0})
        for (const double bandwidth : {0.125, 0.25, 0.5})
            for (const double penalty : penalties) joint.push_back(kernel_candidate(penalty, weight, bandwidth));
    joint.push_back({"paper sigma 50", paper, [](mocapseg::Options& x, double f) { x.graph.sigma *= f; }});
    const Scores b = leave_one_out(joint, "(b) penalty, pose weight and pose bandwidth chosen together, or the paper's method");
    // (c) Penalty and the placement's separation, from "every cut moves" (0) to "none does" (1e6).
    std::vector<Candidate> by_separation;
    for (const double separation : {0.0, 3.0, 9.0, 27.0, 1e6})
        for (const double penalty : penalties) {
            Candidate c = kernel_candidate(penalty, defaults.kernel.pose_weight, defaults.kernel.pose_bandwidth);
            c.options.placement.separation = separation;
            char suffix[48];
            std::snprintf(suffix, sizeof suffix, " separation %g", separation);
            c.name += suffix;
            by_separation.push_back(std::move(c));
        }
    const Scores c = leave_one_out(by_separation, "(c) penalty and placement separation chosen together");

    // 3. The derived sets (short behaviours, subtle changes, 30 fps), scored with the defaults.
    const std::vector<derived::DerivedSet> sets = derived::make_sets(development);
    derived::print_how(sets);
    const std::vector<derived::CaseSet> cases = derived::prepare(sets);
    const std::vector<derived::SetScore> derived_defaults = derived::score(cases, defaults);
    std::printf("\nDerived sets, kernel method with its defaults (A / F1 at 0.5 s). The defaults were chosen on the four "
                "recordings as they are, without these sets, but for the take-edge stage's shortest piece and contrast "
                "(chosen with them: (e) below).\n");
    derived::print_tables(cases, derived_defaults);

    // (d) Leave one recording out together with every take derived from it: the penalty chosen on the
    // other three recordings as they are and on all their derived takes, by the same robust rule, and
    // scored on the fourth and on the takes made from it, set by set.
    // A setting of the kernel method and the key its scores are remembered by.
    struct Setting {
        std::string key;
        mocapseg::Options options;
    };
    const auto with_penalty = [&](double penalty) {
        Setting s{"kernel penalty " + std::to_string(penalty), defaults};
        s.options.change_points.penalty = penalty;
        return s;
    };
    std::map<std::string, std::vector<derived::SetScore>> derived_memo;
    const auto derived_of = [&](const Setting& s) -> const std::vector<derived::SetScore>& {
        auto found = derived_memo.find(s.key);
        if (found == derived_memo.end()) found = derived_memo.emplace(s.key, derived::score(cases, s.options)).first;
        return found->second;
    };
    // Mean A and F1 of the cases of `set` made from `recording`; false when it has none.
    const auto cases_score = [&](std::size_t set, const derived::SetScore& score, const std::string& recording, Score& out) {
        double a = 0, f = 0;
        int n = 0;
        for (std::size_t k = 0; k < cases[set].cases.size(); ++k)
            if (cases[set].cases[k].recording == recording) a += score.cases[k].accuracy, f += score.cases[k].f1, ++n;
        if (n == 0) return false;
        out = {a / n, f / n};
        return true;
    };
    // A + F1 over the recordings `on` as they are and over each set's takes made from them, averaged.
    const auto derived_value = [&](const Setting& setting, const std::vector<std::string>& on) {
        double total = value(scores_of(setting.key, setting.options), on);
        int parts = 1;
        for (std::size_t i = 0; i < cases.size(); ++i) {
            Scores per;
            for (const std::string& r : on)
                if (Score x; cases_score(i, derived_of(setting)[i], r, x)) per[r] = x;
            if (per.empty()) continue;
            std::vector<std::string> have;
            for (const auto& entry : per) have.push_back(entry.first);
            total += mean(per, have, &Score::accuracy) + mean(per, have, &Score::f1);
            ++parts;
        }
        return total / parts;
    };
    // The setting robust_choice picks on the recordings `on` and their derived takes.
    const auto choose_on_derived = [&](std::size_t count, const std::function<Setting(std::size_t, double)>& setting,
                                       const std::vector<std::string>& on) {
        return robust_choice(count, [&](std::size_t c, double f) { return derived_value(setting(c, f), on); });
    };
    const std::vector<double> low_penalties{0.5,    0.5625, 0.625, 0.6875, 0.75,  0.8125,
                                            0.84375, 0.875, 0.9375, 1.0,   1.125, 1.25, 1.5};
    // A default must keep the README's promise that 30, 60 and 120 fps give the same cuts within 0.25 s:
    // a candidate that breaks it on one of the four recordings is not chosen.
    const auto same_at_every_rate = [&](const mocapseg::Options& options) {
        for (const Recording& r : recordings) {
            const mocapseg::Segmentation full = mocapseg::segment(r.features, 120.0, options);
            for (const Eigen::Index step : {2, 4}) {
                Eigen::MatrixXd low((r.features.rows() + step - 1) / step, r.features.cols());
                for (Eigen::Index f = 0; f < low.rows(); ++f) low.row(f) = r.features.row(f * step);
                const mocapseg::Segmentation s = mocapseg::segment(low, 120.0 / static_cast<double>(step), options);
                if (s.cuts.size() != full.cuts.size()) return false;
                for (std::size_t c = 0; c < s.cuts.size(); ++c)
                    if (std::abs(s.cuts[c].time_s - full.cuts[c].time_s) > 0.25) return false;
            }
        }
        return true;
    };
    // The candidates of `all` whose options keep that promise, in order.
    const auto at_every_rate = [&](const auto& all, const auto& options_of) {
        std::decay_t<decltype(all)> kept;
        for (const auto& candidate : all)
            if (same_at_every_rate(options_of(candidate))) kept.push_back(candidate);
        return kept;
    };
    const std::vector<double> consistent = at_every_rate(low_penalties, [&](double penalty) { return with_penalty(penalty).options; });
    std::printf("\nPenalties whose cuts on the four recordings are the same at 120, 60 and 30 fps (within 0.25 s):");
    for (const double penalty : consistent) std::printf(" %g", penalty);
    std::printf("%s\n", consistent.empty() ? " none" : "");
    // Without a candidate, (d) has nothing to choose from: the method breaks the frame-rate promise.
    if (consistent.empty()) {
        std::printf("\nTargets (d): no penalty keeps the cuts of the four recordings at 120, 60 and 30 fps\nNOT MET\n");
        return 1;
    }
    const auto print_held_out = [&](const char* name, const Scores& held_out) {
        std::printf("| %s |", name);
        std::vector<std::string> have, have86, have_exercise;
        for (const std::string& t : trials) {
            const auto found = held_out.find(t);
            if (found == held_out.end()) {
                std::printf(" |");
                continue;
            }
            std::printf(" %.3f / %.3f |", found->second.accuracy, found->second.f1);
            have.push_back(t);
            (derived::source_of(t) == "subject 86" ? have86 : have_exercise).push_back(t);
        }
        for (const auto* group : {&have86, &have_exercise, &have})
            if (group->empty()) std::printf(" |");
            else std::printf(" %.3f / %.3f |", mean(held_out, *group, &Score::accuracy), mean(held_out, *group, &Score::f1));
        std::printf("\n");
    };
    // Leave one recording out together with every take derived from it: `setting` chosen on the other
    // three recordings as they are and on all their derived takes, scored on the fourth and on the takes
    // made from it, set by set. Returns the held-out scores of the four as recorded.
    const auto leave_one_out_derived = [&](std::size_t count, const std::function<Setting(std::size_t, double)>& setting,
                                           const std::function<std::string(std::size_t)>& name) {
        std::map<std::string, std::size_t> chosen;
        for (const std::string& held : trials) {
            std::vector<std::string> others;
            for (const std::string& t : trials)
                if (t != held) others.push_back(t);
            chosen[held] = choose_on_derived(count, setting, others);
        }
        std::printf("| set |");
        for (const std::string& t : trials) std::printf(" %s (%s) |", t.c_str(), name(chosen[t]).c_str());
        std::printf(" 86 mean | exercise mean | mean |\n|---|---|---|---|---|---|---|---|\n");
        std::map<std::string, Setting> held;   // recording -> the setting chosen without it
        for (const std::string& t : trials) held.emplace(t, setting(chosen[t], 1.0));
        Scores four;
        for (const std::string& t : trials) four[t] = scores_of(held.at(t).key, held.at(t).options).at(t);
        print_held_out("the four as recorded", four);
        for (std::size_t i = 0; i < cases.size(); ++i) {
            Scores held_out;
            for (const std::string& t : trials)
                if (Score x; cases_score(i, derived_of(held.at(t))[i], t, x)) held_out[t] = x;
            print_held_out(cases[i].name.c_str(), held_out);
        }
        std::printf("(the same rule on all four and all their takes chooses %s)\n", name(choose_on_derived(count, setting, trials)).c_str());
        return four;
    };
    std::printf("\nLeave-one-recording-out with the derived takes, (d) the penalty chosen on the other three recordings and "
                "every take derived from them (%zu candidates: the penalties above), scored on the held-out recording and its takes "
                "(A / F1 at 0.5 s)\n\n",
                consistent.size());
    const Scores d = leave_one_out_derived(
        consistent.size(), [&](std::size_t c, double f) { return with_penalty(consistent[c] * f); },
        [&](std::size_t c) { return "penalty " + as_written(consistent[c]); });

    // (e) The same for the take-edge stage: its shortest piece and contrast chosen together (the
    // contrast scaled for the robust rule), the penalty at its default.
    struct Edge {
        double shortest, contrast;
    };
    const auto with_edges = [&](Edge edge) {
        Setting s{"take edges " + std::to_string(edge.shortest) + " " + std::to_string(edge.contrast), defaults};
        s.options.edges.shortest = edge.shortest;
        s.options.edges.contrast = edge.contrast;
        return s;
    };
    // As for (d): a candidate whose cuts differ at 120, 60 and 30 fps on one of the four is not chosen.
    std::vector<Edge> grid;
    for (const double shortest : {1.25, 1.5, 1.75})
        for (const double contrast : {0.4, 0.45, 0.5, 0.6}) grid.push_back({shortest, contrast});
    const std::vector<Edge> edges = at_every_rate(grid, [&](Edge edge) { return with_edges(edge).options; });
    std::string candidates;
    for (const Edge& edge : edges) candidates += " " + as_written(edge.shortest) + " s / " + as_written(edge.contrast);
    if (edges.empty()) {
        std::printf("\nTargets (e): no take-edge setting keeps the cuts of the four recordings at 120, 60 and 30 fps\nNOT MET\n");
        return 1;
    }
    const auto edge_setting = [&](std::size_t c, double f) { return with_edges({edges[c].shortest, edges[c].contrast * f}); };
    std::printf("\nLeave-one-recording-out with the derived takes, (e) the take-edge stage's shortest piece and contrast chosen "
                "the same way (of shortest 1.25, 1.5, 1.75 s x contrast 0.4, 0.45, 0.5, 0.6, the %zu whose cuts on the four "
                "recordings are the same at 120, 60 and 30 fps:%s), penalty %g s (A / F1 at 0.5 s)\n\n",
                edges.size(), candidates.c_str(), defaults.change_points.penalty);
    const Scores e = leave_one_out_derived(edges.size(), edge_setting, [&](std::size_t c) {
        return "shortest " + as_written(edges[c].shortest) + " s, contrast " + as_written(edges[c].contrast);
    });

    // (f) The same for the interruption stage's flank (scaled for the robust rule: how long the
    // interrupted behaviour must go on is what decides), its contrast at the default.
    const auto with_flank = [&](double flank) {
        Setting s{"interruption flank " + std::to_string(flank), defaults};
        s.options.interruptions.flank = flank;
        return s;
    };
    const std::vector<double> flanks =
        at_every_rate(std::vector<double>{3.0, 3.5, 4.0, 4.5, 5.0}, [&](double flank) { return with_flank(flank).options; });
    std::string flank_candidates;
    for (const double flank : flanks) flank_candidates += " " + as_written(flank) + " s";
    if (flanks.empty()) {
        std::printf("\nTargets (f): no interruption flank keeps the cuts of the four recordings at 120, 60 and 30 fps\nNOT MET\n");
        return 1;
    }
    std::printf("\nLeave-one-recording-out with the derived takes, (f) the interruption stage's flank chosen the same way (of "
                "3, 3.5, 4, 4.5 and 5 s, the %zu whose cuts on the four recordings are the same at 120, 60 and 30 fps:%s), "
                "contrast %g (A / F1 at 0.5 s)\n\n",
                flanks.size(), flank_candidates.c_str(), defaults.interruptions.contrast);
    const Scores flank_scores = leave_one_out_derived(
        flanks.size(), [&](std::size_t c, double factor) { return with_flank(flanks[c] * factor); },
        [&](std::size_t c) { return "flank " + as_written(flanks[c]) + " s"; });

    std::printf("\nSensitivity: each kernel-method default x0.75 and x1.25 alone (mean A / mean F1 at 0.5 s)\n\n");
    std::printf("| option | default | x0.75 | x1.25 | largest F1 drop |\n|---|---|---|---|---|\n");
    const double base_f1 = mean(scores_of("kernel default", defaults), trials, &Score::f1);
    // The method's durations and weights, by key (the variance kept is a share, the paper's 0.9, and stays).
    std::vector<std::pair<std::string, double>> tunable;
    mocapseg::Options::method_fields(defaults, [&](const auto& v, const mocapseg::OptionField& field) {
        if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
            if (std::string(field.key) != "variance") tunable.emplace_back(field.key, static_cast<double>(v));
    });
    const auto scaled = [&](const std::string& key, double factor) {
        mocapseg::Options o = defaults;
        mocapseg::Options::method_fields(o, [&](auto& v, const mocapseg::OptionField& field) {
            if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
                if (key == field.key) v *= factor;
        });
        return o;
    };
    double worst_drop = 0;
    std::vector<derived::Variant> derived_variants;
    for (const auto& [key, value] : tunable) {
        double drop = 0;
        std::printf("| %s | %g |", key.c_str(), value);
        for (const double f : {0.75, 1.25}) {
            derived_variants.push_back({key, f, derived::score(cases, scaled(key, f))});
            const Scores& s = scores_of(key + " x" + std::to_string(f), scaled(key, f));
            std::printf(" %.3f / %.3f |", mean(s, trials, &Score::accuracy), mean(s, trials, &Score::f1));
            drop = std::max(drop, base_f1 - mean(s, trials, &Score::f1));
        }
        worst_drop = std::max(worst_drop, drop);
        std::printf(" %.3f |\n", drop);
    }
    std::printf("\nSensitivity on the derived sets: mean F1 at 0.5 s with each default x0.75 and x1.25 alone\n\n");
    derived::print_sensitivity(cases, derived_defaults, derived_variants);
    bool ok = worst_drop <= 0.05 + 1e-9;
    for (const auto& [name, held_out] : {std::make_pair("(a)", a), std::make_pair("(b)", b), std::make_pair("(c)", c), std::make_pair("(d)", d),
                                         std::make_pair("(e)", e), std::make_pair("(f)", flank_scores)}) {
        const double loo_a = mean(held_out, trials, &Score::accuracy), loo_f1 = mean(held_out, trials, &Score::f1);
        std::printf("\nTargets %s: leave-one-out mean A %.3f (>= 0.95), F1 %.3f (>= 0.90)", name, loo_a, loo_f1);
        ok = ok && loo_a >= 0.95 && loo_f1 >= 0.90;
    }
    std::printf("\nLargest sensitivity drop of mean F1: %.3f (<= 0.05)\n", worst_drop);
    std::printf("%s\n", ok ? "all met" : "NOT MET");
    return ok ? 0 : 1;
}
