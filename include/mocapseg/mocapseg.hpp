// SPDX-License-Identifier: MIT
#pragma once
// Umbrella header: the stable API of mocapseg, layer by layer in the order data flows (see the
// README's ARCHITECTURE section). What is not API lives in mocapseg/detail/ and src/.
#include "mocapseg/error.hpp"
#include "mocapseg/result.hpp"

#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/behaviour_names.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/bvh_export.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/io/scene.hpp"
#include "mocapseg/io/skeleton.hpp"
#include "mocapseg/io/synthetic.hpp"

#include "mocapseg/features/convert.hpp"
#include "mocapseg/features/extractor.hpp"
#include "mocapseg/features/joint_map.hpp"
#include "mocapseg/features/motion_source.hpp"

#include "mocapseg/stages/behaviours.hpp"
#include "mocapseg/stages/change_points.hpp"
#include "mocapseg/stages/clip_kernel.hpp"
#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/cut_count.hpp"
#include "mocapseg/stages/cut_placement.hpp"
#include "mocapseg/stages/cut_score.hpp"
#include "mocapseg/stages/cycle_merge.hpp"
#include "mocapseg/stages/embedding.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/graph.hpp"
#include "mocapseg/stages/kmeans.hpp"
#include "mocapseg/stages/label_runs.hpp"
#include "mocapseg/stages/similarity.hpp"
#include "mocapseg/stages/similarity_band.hpp"
#include "mocapseg/stages/transition_merge.hpp"

#include "mocapseg/pipeline/observer.hpp"
#include "mocapseg/pipeline/options.hpp"
#include "mocapseg/pipeline/segmenter.hpp"

#include "mocapseg/base/atomic_file.hpp"
#include "mocapseg/outputs/formats.hpp"
#include "mocapseg/outputs/output_plan.hpp"
#include "mocapseg/outputs/report.hpp"
#include "mocapseg/outputs/split.hpp"

#include "mocapseg/eval/metrics.hpp"
#include "mocapseg/eval/truth.hpp"
