#include "core/planning/planners.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::planning {

const char* BranchName(Branch branch) {
  switch (branch) {
    case Branch::kTargeted:
      return "targeted";
    case Branch::kExploration:
      return "exploration";
    case Branch::kRoi:
      return "roi";
    case Branch::kNone:
      return "none";
  }
  return "none";
}

const char* PlannerTypeName(PlannerType type) {
  switch (type) {
    case PlannerType::kNbvsc:
      return "nbvsc";
    case PlannerType::kRvp:
      return "rvp";
    case PlannerType::kRvpVpd:
      return "rvp_vpd";
  }
  return "nbvsc";
}

namespace {

// --- The shared filter-and-score step ---

// One evaluated list and what happened to its samples.
struct ScoredList {
  std::vector<Viewpoint> candidates;  // passed every filter, ranked by utility (best first)
  size_t num_targets = 0;
  int drawn = 0;
  int rejected_by_sampler = 0;
  int checked_by_vpd = 0;
  int rejected_by_vpd = 0;
  int unreachable = 0;
};

// Filters a sample set and scores what is left: VpD (when vpd is set; dropped below min_vpd),
// reachability, then gain(index in the set, viewpoint) times VpD, and the utility. No gain is
// computed for a dropped candidate. The result is ranked (stable: ties keep draw order).
template <typename GainFn>
ScoredList FilterAndScore(const SampleSet& set, const PlanningInput& input, const VpdConfig* vpd,
                          double alpha, GainFn gain) {
  ScoredList list;
  list.num_targets = set.num_targets;
  list.drawn = set.drawn;
  list.rejected_by_sampler = set.rejected;
  const Eigen::Vector3d camera_W = input.T_W_camera.translation();
  for (size_t i = 0; i < set.viewpoints.size(); ++i) {
    Viewpoint vp = set.viewpoints[i];
    vp.vpd = 1.0;
    if (vpd != nullptr) {
      ++list.checked_by_vpd;
      vp.vpd = MinDissimilarity(vp, input.past, *vpd);
      if (vp.vpd < vpd->min_vpd) {
        ++list.rejected_by_vpd;
        continue;
      }
    }
    if (!input.reachable(vp.T_W_C)) {
      ++list.unreachable;
      continue;
    }
    vp.gain = gain(i, vp) * vp.vpd;
    vp.utility = Utility(vp.gain, vp.origin_W, camera_W, alpha);
    NBV_DCHECK(std::isfinite(vp.gain) && std::isfinite(vp.utility));
    list.candidates.push_back(std::move(vp));
  }
  std::stable_sort(list.candidates.begin(), list.candidates.end(),
                   [](const Viewpoint& a, const Viewpoint& b) { return a.utility > b.utility; });
  return list;
}

std::string Describe(const char* name, const ScoredList& list) {
  std::ostringstream os;
  os << name << ": " << list.num_targets << " targets, " << list.drawn << " drawn, "
     << list.rejected_by_sampler << " rejected by the sampler, " << list.rejected_by_vpd
     << " by VpD, " << list.unreachable << " unreachable, " << list.candidates.size() << " kept";
  return os.str();
}

void Count(const ScoredList& list, PlanningOutput* out) {
  out->sampled += list.drawn;
  out->kept += static_cast<int>(list.candidates.size());
  out->vpd_checked += list.checked_by_vpd;
  out->vpd_dropped += list.rejected_by_vpd;
}

// Exploration contours (both planners' exploration list), scored with the multi-ray gain or,
// with roi_vicinity_gain (RVP's default), with the ROI-vicinity gain towards each target.
ScoredList ExplorationList(const PlanningInput& input, const PlannerConfig& config,
                           const VpdConfig* vpd, bool roi_vicinity_gain, Rng& rng) {
  const SampleSet set = SampleContours(*input.map, input.sampling_box_W, input.workspace_W,
                                       input.T_W_camera.linear(), config.exploration, rng);
  return FilterAndScore(set, input, vpd, config.alpha, [&](size_t, const Viewpoint& vp) {
    return roi_vicinity_gain ? RoiVicinityGain(*input.map, vp.origin_W, vp.target_W, config.gain)
                             : MultiRayUnknownGain(*input.map, vp, config.ray_bundle, config.gain);
  });
}

void CheckInput(const PlanningInput& input) {
  NBV_CHECK_MSG(input.map != nullptr, "PlanningInput.map must be set");
  NBV_CHECK_MSG(static_cast<bool>(input.reachable), "PlanningInput.reachable must be set");
}

// --- NBV-SC ---

class NbvscPlanner final : public ViewpointPlanner {
 public:
  explicit NbvscPlanner(const PlannerConfig& config) : config_(config) {}

  std::string name() const override { return "nbvsc"; }

  PlanningOutput Plan(const PlanningInput& input, Rng& rng) const override {
    CheckInput(input);
    static const std::vector<completion::TrackedShape> kNoShapes;
    const std::vector<completion::TrackedShape>& shapes =
        input.shapes != nullptr ? *input.shapes : kNoShapes;
    PlanningOutput out;
    std::string note;
    if (std::any_of(shapes.begin(), shapes.end(), UsesMissingSurface)) {
      const SampleSet set =
          SampleMissingSurface(*input.map, shapes, input.workspace_W, input.T_W_camera.linear(),
                               config_.nbvsc.targeted, rng);
      ScoredList list = FilterAndScore(
          set, input, &config_.vpd, config_.alpha, [&](size_t i, const Viewpoint& vp) {
            const completion::MissingSurface& missing =
                shapes[static_cast<size_t>(set.shape_indices[i])].missing;
            return MissingSurfaceGain(missing.num_missing, config_.nbvsc.n_min, vp.direction_W,
                                      missing.complete_center_W, missing.missing_centroid_W);
          });
      Count(list, &out);
      // Ranked, so the candidates above the threshold are a prefix.
      const double min_utility = config_.nbvsc.min_utility;
      const auto end = std::find_if(list.candidates.begin(), list.candidates.end(),
                                    [&](const Viewpoint& vp) { return vp.utility <= min_utility; });
      list.candidates.erase(end, list.candidates.end());
      std::ostringstream os;
      os << Describe("targeted", list) << ", " << list.candidates.size() << " with utility > "
         << min_utility;
      note = os.str();
      if (!list.candidates.empty()) {
        out.branch = Branch::kTargeted;
        out.ranked = std::move(list.candidates);
        out.note = note;
        return out;
      }
      note += "; ";
    } else {
      note = "targeted: no active shape with a missing surface; ";
    }
    ScoredList exploration =
        ExplorationList(input, config_, &config_.vpd, /*roi_vicinity_gain=*/false, rng);
    Count(exploration, &out);
    out.note = note + Describe("exploration", exploration);
    out.branch = exploration.candidates.empty() ? Branch::kNone : Branch::kExploration;
    out.ranked = std::move(exploration.candidates);
    return out;
  }

 private:
  PlannerConfig config_;
};

// --- RVP and RVP+VPD ---

class RvpPlanner final : public ViewpointPlanner {
 public:
  RvpPlanner(const PlannerConfig& config, bool use_vpd) : config_(config), use_vpd_(use_vpd) {}

  std::string name() const override { return use_vpd_ ? "rvp_vpd" : "rvp"; }

  PlanningOutput Plan(const PlanningInput& input, Rng& rng) const override {
    CheckInput(input);
    const VpdConfig* vpd = use_vpd_ ? &config_.vpd : nullptr;
    // Both lists every iteration, as the baseline's planner loop.
    const SampleSet roi_set = SampleRoiContours(*input.map, input.sampling_box_W, input.workspace_W,
                                                input.T_W_camera.linear(), config_.rvp.roi, rng);
    ScoredList roi =
        FilterAndScore(roi_set, input, vpd, config_.alpha, [&](size_t, const Viewpoint& vp) {
          return RoiVicinityGain(*input.map, vp.origin_W, vp.target_W, config_.gain);
        });
    ScoredList exploration = ExplorationList(
        input, config_, vpd, config_.rvp.exploration_gain == RvpExplorationGain::kRoiVicinity, rng);

    PlanningOutput out;
    Count(roi, &out);
    Count(exploration, &out);
    const double min_best = config_.rvp.roi_min_best_utility;
    const bool use_roi = !roi.candidates.empty() && roi.candidates.front().utility > min_best;
    std::ostringstream os;
    os << Describe("roi", roi) << "; " << Describe("exploration", exploration) << "; using the "
       << (use_roi ? "roi" : "exploration") << " list (roi best utility "
       << (roi.candidates.empty() ? std::string("none")
                                  : std::to_string(roi.candidates.front().utility))
       << (use_roi ? " > " : ", not > ") << min_best << ")";
    out.note = os.str();
    if (use_roi) {
      out.branch = Branch::kRoi;
      out.ranked = std::move(roi.candidates);
    } else {
      out.branch = exploration.candidates.empty() ? Branch::kNone : Branch::kExploration;
      out.ranked = std::move(exploration.candidates);
    }
    return out;
  }

 private:
  PlannerConfig config_;
  bool use_vpd_;
};

}  // namespace

std::unique_ptr<ViewpointPlanner> MakePlanner(const PlannerConfig& config) {
  config::CheckConfig(config, "PlannerConfig");
  NBV_CHECK_MSG(config.nbvsc.n_min >= 1, "PlannerConfig.nbvsc.n_min must be >= 1");
  switch (config.type) {
    case PlannerType::kNbvsc:
      return std::make_unique<NbvscPlanner>(config);
    case PlannerType::kRvp:
      return std::make_unique<RvpPlanner>(config, /*use_vpd=*/false);
    case PlannerType::kRvpVpd:
      return std::make_unique<RvpPlanner>(config, /*use_vpd=*/true);
  }
  NBV_CHECK_MSG(false, "unknown PlannerType");
  return nullptr;
}

}  // namespace nbv::planning
