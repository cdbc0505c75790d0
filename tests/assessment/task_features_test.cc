// The task-feature outcome: relative, appearance-normalised features with kernels centred on
// bin centres, the explicit smoothing and the bounded confidence, on crafted tracks.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/assessment/divergence.h"
#include "sagat/assessment/learning.h"
#include "sagat/assessment/outcome.h"
#include "sagat/assessment/threshold.h"
#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using testing::State;

constexpr double kPi = 3.14159265358979323846;

OutcomeParams FeatureParams(int time_bins = 12) {
  OutcomeParams p;
  p.kind = OutcomeKind::kTaskFeatures;
  p.time_bins = time_bins;
  return p;
}

// A shake seen by the camera: n frames over τ ∈ [0, 1] of a T-second task, the region's
// centroid oscillating ±amplitude_px at `hz` about (160, 120), the gripper's image point
// `hand_offset` px to its left; `slip_px(τ)` moves the region relative to the gripper (down the
// image), `liquid(τ)` the fraction of the liquid out of the object.
ActionRegionTrack ShakeTrack(double amplitude_px, double hz, double area_scale,
                             const std::function<double(double)>& slip_px,
                             const std::function<double(double)>& liquid, int n = 143,
                             double duration = 4.75) {
  ActionRegionTrack track;
  track.focal_px = 262.5;
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) / (n - 1);
    const double t = tau * duration;
    const double u_hand = 160 + amplitude_px * std::sin(2 * kPi * hz * t) - 30;
    const double v_hand = 120;
    const double slip = slip_px(tau);
    track.tau.push_back(tau);
    track.states.push_back(State(u_hand + 30, v_hand + slip, 0.1, 0.004 * area_scale));
    track.gripper_px.push_back({u_hand, v_hand});
    track.liquid_out.push_back(liquid(tau));
  }
  return track;
}

const auto kNoSlip = [](double) { return 0.0; };
const auto kDry = [](double) { return 0.0; };

TEST(TaskFeatures, TheDemonstratedStartSitsOnABinCentre) {
  // a region that does not move: every visual feature is 0 at every frame
  const OutcomeParams p = FeatureParams(4);
  const Outcome o = CalcOutcome(ShakeTrack(0, 2, 1, kNoSlip, kDry), p);
  ASSERT_EQ(o.distribution.size(), p.num_bins());
  int offset = 0;
  for (int f = 0; f < 6; ++f) {
    const int bins = p.feature_bins(f);
    const int centre = (bins - 2) / 2;  // k = 0 of −K…K
    EXPECT_DOUBLE_EQ(p.feature_centre(f, centre), 0.0) << f;
    const auto block = o.distribution.segment(offset, bins);
    Eigen::Index arg_max = 0;
    block.maxCoeff(&arg_max);
    EXPECT_EQ(arg_max, centre) << "feature " << f;
    // the kernel is symmetric about the centre: no edge next to the demonstrated state
    EXPECT_NEAR(block[centre - 1], block[centre + 1], 1e-15) << f;
    offset += bins;
  }
}

TEST(TaskFeatures, AreAppearanceNormalised) {
  // the same motion seen on a region of twice the area gives the same outcome (area ratio);
  // with region units the positions scale out too when the region is larger
  const OutcomeParams p = FeatureParams();
  const Outcome small = CalcOutcome(ShakeTrack(15, 2, 1, kNoSlip, kDry), p);
  const Outcome large = CalcOutcome(ShakeTrack(15, 2, 2, kNoSlip, kDry), p);
  EXPECT_NEAR(CalcKlDivergence(small.distribution, large.distribution), 0.0, 1e-12);
}

TEST(TaskFeatures, KlZeroGivesABoundedConfidenceThatIsNotCertainty) {
  const OutcomeParams p = FeatureParams();
  const Outcome a = CalcOutcome(ShakeTrack(15, 2, 1, kNoSlip, kDry), p);
  // smoothing is explicit: every bin has at least ε / (1 + n ε)
  const double n = static_cast<double>(p.num_bins());
  EXPECT_GE(a.distribution.minCoeff(), p.epsilon / (1 + n * p.epsilon) * (1 - 1e-12));
  EXPECT_NEAR(a.distribution.sum(), 1.0, 1e-12);
  // an identical candidate: D = 0 exactly
  const Confidence raw = CalcConfidence({a}, a, ConfidenceOptions{});
  EXPECT_EQ(raw.kl[0], 0.0);
  EXPECT_DOUBLE_EQ(raw.confidence, 1e9);  // the paper's form: bounded only by D_min
  // the normalised form: C = 1 / (1 + D / D_ref) ≤ 1, so δ keeps its meaning
  ConfidenceOptions normalised;
  normalised.reference_divergence = 0.05;
  const Confidence c = CalcConfidence({a}, a, normalised);
  EXPECT_EQ(c.confidence, 1.0);
  // and a classifier fitted on such confidences does not call it certain
  const ConfidenceThreshold t = FitThreshold({0.1, 0.2, 0.3, 0.45, 0.5, 0.7, 0.8, 0.9},
                                             {false, false, true, false, true, false, true, true});
  EXPECT_LT(t.CalcProbability(c.confidence), 1.0);
  // support: a candidate that leaves every remembered bin still has a finite D
  const Outcome far = CalcOutcome(
      ShakeTrack(
          80, 0.5, 1, [](double tau) { return 40 * tau; }, [](double tau) { return tau; }),
      p);
  const double d = CalcKlDivergence(a.distribution, far.distribution);
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_LE(d, std::log((1 + n * p.epsilon) / p.epsilon));
  EXPECT_GT(ConfidenceOfDivergence(d, normalised), 0.0);
}

TEST(TaskFeatures, ASlippingShakeScoresBelowACleanOneOnTheSameObject) {
  // A: clean shakes (the region moves with the gripper, no liquid out), two amplitudes
  const OutcomeParams p = FeatureParams(ChooseTimeBins(0.5, 4.75));
  const std::vector<Outcome> successes = {CalcOutcome(ShakeTrack(15, 2, 1, kNoSlip, kDry), p),
                                          CalcOutcome(ShakeTrack(16, 2, 1, kNoSlip, kDry), p)};
  ConfidenceOptions options;
  options.reference_divergence = 0.01;
  const double clean =
      CalcConfidence(successes, CalcOutcome(ShakeTrack(15.5, 2, 1, kNoSlip, kDry), p), options)
          .confidence;
  // a slip of 23 mm at the 0.8 m camera (7.5 px) that builds up over the first half
  const auto slip = [](double tau) { return 7.5 * std::min(1.0, 2 * tau); };
  const double slipping =
      CalcConfidence(successes, CalcOutcome(ShakeTrack(15.5, 2, 1, slip, kDry), p), options)
          .confidence;
  // and a spill: a fifth of the liquid leaves the object
  const auto spill = [](double tau) { return 0.2 * tau; };
  const double spilling =
      CalcConfidence(successes, CalcOutcome(ShakeTrack(15.5, 2, 1, kNoSlip, spill), p), options)
          .confidence;
  EXPECT_GT(clean, slipping);
  EXPECT_GT(clean, spilling);
  EXPECT_GT(clean, 0.5);
  EXPECT_LT(slipping, 0.5 * clean);
}

TEST(TaskFeatures, TheRestReferenceSeesWhatTheClosingGraspDid) {
  // two handovers that carry the region the same way from their first task frame; in one the
  // closing grasp had already turned the object by 20°, covered a third of the region and
  // pushed it 5.25 px down against the fingers
  const auto carried = [](double turned, double covered, double pushed_px) {
    ActionRegionTrack track = ShakeTrack(0, 2, 1 - covered, kNoSlip, kDry);
    for (auto& s : track.states) s.orientation_rad += turned;
    track.has_rest = true;
    track.rest = State(160, 120, 0.1, 0.004);  // upright and whole, before the grasp
    track.has_grasp_start = true;              // the open hand arrived, 30 px to the left
    track.grasp_start = State(160, 120 - pushed_px, 0.1, 0.004 * (1 - covered));
    track.grasp_start_gripper_px = {130, 120};
    return track;
  };
  const ActionRegionTrack clean = carried(0, 0, 0), turned = carried(20 * kPi / 180, 1.0 / 3, 5.25);
  OutcomeParams p = FeatureParams();
  // relative to the first task frame the two are the same
  EXPECT_EQ(CalcOutcome(clean, p), CalcOutcome(turned, p));
  // relative to the rest state the turn and the cover are seen
  p.reference = FeatureReference::kRest;
  const Outcome a = CalcOutcome(clean, p);
  const auto kl_to_clean = [&](const ActionRegionTrack& t) {
    return CalcKlDivergence(a.distribution, CalcOutcome(t, p).distribution);
  };
  const double all_three = kl_to_clean(turned);
  for (const ActionRegionTrack& one :
       {carried(20 * kPi / 180, 0, 0), carried(0, 1.0 / 3, 0), carried(0, 0, 5.25)}) {
    EXPECT_GT(kl_to_clean(one), 0.01);  // each alone is seen
    EXPECT_LT(kl_to_clean(one), all_three);
  }
  // and a clean grasp still matches its rest state: every x₆ at 0
  EXPECT_NEAR(a.states(0, 6), 0.0, 1e-12);
  EXPECT_NEAR(CalcOutcome(turned, p).states(0, 6), 2.0, 1e-9);  // 20° in 10° bandwidths
  // 5.25 px / f_x = 0.02: two in-hand bandwidths, from before the hand closed
  EXPECT_NEAR(CalcOutcome(turned, p).states(0, 4), 2.0, 1e-9);
  EXPECT_NEAR(a.states(0, 4), 0.0, 1e-12);
  // a rest state that was not seen falls back to the first task frame
  ActionRegionTrack hidden = turned;
  hidden.rest.visible = false;
  hidden.has_grasp_start = false;
  p.reference = FeatureReference::kRest;
  OutcomeParams task_start = FeatureParams();
  EXPECT_EQ(CalcOutcome(hidden, p), CalcOutcome(turned, task_start));
}

TEST(TaskFeatures, MetricPositionsDoNotSeeARegionCarriedTowardsTheCamera) {
  // the hand carries the object from 0.9 m to 0.45 m in front of the camera along its optical
  // axis; the region sits 4 cm right of the gripper and does not move in the hand, so its
  // image offset from the gripper and from the centre doubles
  const double f = 262.5;
  const Eigen::Vector2d c(159.5, 119.5);
  ActionRegionTrack track;
  track.focal_px = f;
  track.principal_px = c;
  const int n = 61;
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) / (n - 1);
    const double z = 0.9 - 0.45 * tau;
    const Eigen::Vector2d gripper = c + Eigen::Vector2d(0.0, 0.02) * (f / z);
    const Eigen::Vector2d region = c + Eigen::Vector2d(0.04, 0.02) * (f / z);
    track.tau.push_back(tau);
    track.states.push_back(State(region.x(), region.y(), 0.1, 0.004 * 0.81 / (z * z)));
    track.gripper_px.push_back(gripper);
    track.gripper_depth_m.push_back(z);
  }
  OutcomeParams p = FeatureParams();
  // in image units the region seems to move right and to slip 4 bandwidths in the hand
  const Eigen::MatrixXd image = CalcOutcome(track, p).states;
  EXPECT_NEAR(image(n - 1, 1) * p.position_bandwidth, 0.04 / 0.45 - 0.04 / 0.9, 1e-9);
  EXPECT_NEAR(image(n - 1, 3) * p.hand_bandwidth, 0.04 / 0.45 - 0.04 / 0.9, 1e-9);
  // in metres it moved along the axis only, and not at all in the hand
  p.position_unit = PositionUnit::kMetric;
  const Eigen::MatrixXd metric = CalcOutcome(track, p).states;
  for (int i = 0; i < n; ++i) {
    for (int col : {1, 2, 3, 4}) EXPECT_NEAR(metric(i, col), 0.0, 1e-9) << i << " " << col;
  }
  // a real slip of 1 cm down the hand at the end is one hand bandwidth in metres
  track.states.back().centroid_px.y() += 0.01 * f / 0.45;
  EXPECT_NEAR(CalcOutcome(track, p).states(n - 1, 4), 1.0, 1e-9);
  EXPECT_NEAR(CalcOutcome(track, p).states(n - 1, 2), 0.01 / p.position_bandwidth, 1e-9);
  // without the gripper's depth the metric unit is refused
  track.gripper_depth_m.clear();
  EXPECT_THROW(CalcOutcome(track, p), InputError);
}

TEST(TaskFeatures, TheElongationWeightedRotationIgnoresTheAxisOfARoundRegion) {
  // the region's axis turns by 20° over the task: on an elongated region (axes 3:1) that is a
  // rotation; on a near-round one (axes 1.05:1) the same angle is the noise of an ill-defined
  // axis
  const auto turning = [](double major_px, double minor_px) {
    ActionRegionTrack track = ShakeTrack(0, 2, 1, kNoSlip, kDry);
    for (size_t i = 0; i < track.states.size(); ++i) {
      track.states[i].orientation_rad = 0.1 + 20 * kPi / 180 * track.tau[i];
      track.states[i].major_axis_px = major_px;
      track.states[i].minor_axis_px = minor_px;
    }
    return track;
  };
  OutcomeParams p = FeatureParams();
  ASSERT_EQ(p.orientation_measure, OrientationMeasure::kAngle);
  const double end = 20 * kPi / 180 / p.orientation_bandwidth;  // 2 bandwidths
  // the angle alone: both regions turn 20°
  EXPECT_NEAR(CalcOutcome(turning(30, 10), p).states.bottomRows(1)(0, 6), end, 1e-9);
  EXPECT_NEAR(CalcOutcome(turning(21, 20), p).states.bottomRows(1)(0, 6), end, 1e-9);
  // weighted: e = (M² − m²) / (M² + m²) = 0.8 for 3:1, 0.049 for 1.05:1
  p.orientation_measure = OrientationMeasure::kElongationWeighted;
  EXPECT_NEAR(CalcOutcome(turning(30, 10), p).states.bottomRows(1)(0, 6), 0.8 * end, 1e-9);
  EXPECT_NEAR(CalcOutcome(turning(21, 20), p).states.bottomRows(1)(0, 6), 41.0 / 841 * end, 1e-9);
  // so the round region's outcome stays next to one that did not turn
  const Outcome still = CalcOutcome(turning(21, 20), FeatureParams());
  ActionRegionTrack not_turning = turning(21, 20);
  for (auto& s : not_turning.states) s.orientation_rad = 0.1;
  EXPECT_LT(CalcKlDivergence(CalcOutcome(not_turning, p).distribution,
                             CalcOutcome(turning(21, 20), p).distribution),
            0.1 * CalcKlDivergence(CalcOutcome(not_turning, FeatureParams()).distribution,
                                   still.distribution));
  // the name round-trips and a misspelt one is refused with the accepted names
  EXPECT_EQ(ParseOrientationMeasure(OrientationMeasureName(p.orientation_measure)),
            OrientationMeasure::kElongationWeighted);
  try {
    ParseOrientationMeasure("elongated", "--orientation");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'elongated' (expected angle or elongation_weighted)"),
              std::string::npos)
        << e.what();
  }
}

// x₈ sees what the handover's clearance criterion judges: a hand on the receiver's part (the
// region touches the gripper in the image) differs from one clear of it, which the other
// features, all relative to the reference, do not tell apart.
TEST(TaskFeatures, TheClearanceSeesAHandOnTheReceiversPart) {
  const auto with_gap = [](double gap_px) {
    ActionRegionTrack track = ShakeTrack(0, 2, 1, kNoSlip, kDry);
    for (auto& s : track.states) s.gripper_gap_px = gap_px;
    track.gripper_depth_m.assign(track.tau.size(), 0.5);
    return track;
  };
  OutcomeParams p = FeatureParams();
  p.position_unit = PositionUnit::kMetric;
  ASSERT_FALSE(p.clearance);
  const int bins = p.num_bins();
  const ActionRegionTrack clear = with_gap(21), touching = with_gap(1);
  // without x₈ the two are one outcome
  EXPECT_EQ(CalcOutcome(clear, p), CalcOutcome(touching, p));
  p.clearance = true;
  EXPECT_EQ(p.num_bins(), bins + p.time_bins * (6 + 2));  // k = 0…6 of 5 mm, and not visible
  const Outcome a = CalcOutcome(clear, p);
  EXPECT_EQ(a.states.cols(), 1 + 8);
  // 21 px at 0.5 m is 40 mm: beyond the 30 mm range, so it counts as 30 mm (6 bandwidths)
  EXPECT_NEAR(a.states(0, 8), 6.0, 1e-9);
  EXPECT_NEAR(CalcOutcome(touching, p).states(0, 8), 1 * 0.5 / 262.5 / p.clearance_bandwidth, 1e-9);
  ConfidenceOptions options;
  options.reference_divergence = 0.01;
  const double c_clear = CalcConfidence({a}, CalcOutcome(with_gap(30), p), options).confidence;
  const double c_touching = CalcConfidence({a}, CalcOutcome(touching, p), options).confidence;
  EXPECT_EQ(c_clear, 1.0);  // both beyond the range
  EXPECT_LT(c_touching, 0.5);
  // a gap that is not seen (no gripper in view) goes to the not-visible bin, not to 0
  EXPECT_FALSE(CalcOutcome(with_gap(std::numeric_limits<double>::quiet_NaN()), p) ==
               CalcOutcome(touching, p));
  p.clearance_bandwidth = 0;
  EXPECT_THROW(CalcOutcome(clear, p), InputError);
}

// With the depth camera's measure x₈ is the 3-D gap in metres: a hand 2 cm in front of the
// receiver's part touches it in the image (1 px) but is 4 bandwidths from it in depth.
TEST(TaskFeatures, TheDepthClearanceSeesHowFarInFrontTheHandIs) {
  const auto with_gaps = [](double gap_px, double gap_m) {
    ActionRegionTrack track = ShakeTrack(0, 2, 1, kNoSlip, kDry);
    for (auto& s : track.states) {
      s.gripper_gap_px = gap_px;
      s.gripper_gap_m = gap_m;
    }
    track.gripper_depth_m.assign(track.tau.size(), 0.5);
    return track;
  };
  OutcomeParams p = FeatureParams();
  p.position_unit = PositionUnit::kMetric;
  p.clearance = true;
  ASSERT_EQ(p.clearance_measure, ClearanceMeasure::kImage);
  const ActionRegionTrack in_front = with_gaps(1, 0.02), on_it = with_gaps(1, 0.001);
  // the image cannot tell them apart
  EXPECT_EQ(CalcOutcome(in_front, p), CalcOutcome(on_it, p));
  p.clearance_measure = ClearanceMeasure::kDepth;
  EXPECT_NEAR(CalcOutcome(in_front, p).states(0, 8), 0.02 / p.clearance_bandwidth, 1e-9);
  EXPECT_NEAR(CalcOutcome(on_it, p).states(0, 8), 0.001 / p.clearance_bandwidth, 1e-9);
  // past the range: the range; not measured (no depth): the not-visible bin, not 0
  EXPECT_NEAR(CalcOutcome(with_gaps(1, 0.1), p).states(0, 8), 6.0, 1e-9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(CalcOutcome(with_gaps(1, nan), p) == CalcOutcome(with_gaps(1, 0), p));
  ConfidenceOptions options;
  options.reference_divergence = 0.01;
  const Outcome clear = CalcOutcome(in_front, p);
  EXPECT_LT(CalcConfidence({clear}, CalcOutcome(on_it, p), options).confidence, 0.5);
  // the names round-trip; a misspelt one is refused with the accepted names
  EXPECT_EQ(ParseClearanceMeasure(ClearanceMeasureName(ClearanceMeasure::kDepth)),
            ClearanceMeasure::kDepth);
  try {
    ParseClearanceMeasure("rgbd", "--clearance-measure");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'rgbd' (expected image or depth)"), std::string::npos)
        << e.what();
  }
}

// x₉, x₁₀ see what the handover's still window judges: the object creeping 3 mm in the hand
// over the last 0.5 s, a third of x₃'s bandwidth, is 1.5 bandwidths of x₁₀.
TEST(TaskFeatures, TheHandRateSeesTheObjectCreepInTheHandAtTheEnd) {
  constexpr double kDuration = 4.75, kDepth = 0.5, kFocal = 262.5;
  const double creep_px = 0.003 * kFocal / kDepth;  // 3 mm at the gripper's depth
  const double creep_start = 1 - 0.5 / kDuration;
  const auto track_of = [&](double creep) {
    ActionRegionTrack track = ShakeTrack(
        15, 2, 1,
        [&](double tau) {
          return tau > creep_start ? creep * (tau - creep_start) / (1 - creep_start) : 0.0;
        },
        kDry, 143, kDuration);
    track.gripper_depth_m.assign(track.tau.size(), kDepth);
    track.span_s = kDuration;
    return track;
  };
  OutcomeParams p = FeatureParams();
  p.position_unit = PositionUnit::kMetric;
  const ActionRegionTrack still = track_of(0), creeping = track_of(creep_px);
  ConfidenceOptions options;
  options.reference_divergence = 0.001;
  const double without =
      CalcConfidence({CalcOutcome(still, p)}, CalcOutcome(creeping, p), options).confidence;
  p.hand_rate = true;
  EXPECT_EQ(p.num_task_features(), 9);
  EXPECT_EQ(p.hand_rate_feature(), 7);
  const Outcome o = CalcOutcome(creeping, p);
  ASSERT_EQ(o.states.cols(), 1 + 9);
  const Eigen::Index last = o.states.rows() - 1;
  EXPECT_NEAR(o.states(last, 1 + 8), 1.5, 1e-6);  // x₁₀ (down the image) at the end
  EXPECT_NEAR(o.states(last, 1 + 3), 0.3, 1e-6);  // x₄: the same 3 mm, in 10 mm bandwidths
  EXPECT_NEAR(o.states(70, 1 + 8), 0.0, 1e-12);   // before the creep: no in-hand motion
  const double with = CalcConfidence({CalcOutcome(still, p)}, o, options).confidence;
  EXPECT_LT(with, without);
  // the creep costs a third of the confidence with x₉, x₁₀ (0.65), a twentieth without (0.95)
  EXPECT_LT(with, 0.7);
  EXPECT_GT(without, 0.9);
  // the same outcome after x₈ is switched on, x₉ moved one column on
  p.clearance = true;
  EXPECT_EQ(p.hand_rate_feature(), 8);
  // a track whose time span is not known has x₉, x₁₀ not visible
  ActionRegionTrack unknown = creeping;
  unknown.span_s = 0;
  p.clearance = false;
  EXPECT_GT(CalcOutcome(unknown, p).states(last, 1 + 8), 10);
  p.hand_rate_lag = 0;
  EXPECT_THROW(p.Validate(), InputError);
}

// The divergence split by feature sums to D and puts a creep in the hand on x₉, x₁₀.
TEST(TaskFeatures, TheDivergenceByFeatureSaysWhichFeatureIsFar) {
  OutcomeParams p = FeatureParams();
  p.hand_rate = true;
  const auto creep = [](double tau) { return tau > 0.8 ? 20 * (tau - 0.8) : 0.0; };
  ActionRegionTrack still = ShakeTrack(15, 2, 1, kNoSlip, kDry);
  ActionRegionTrack creeping = ShakeTrack(15, 2, 1, creep, kDry);
  still.span_s = creeping.span_s = 4.75;
  const Outcome a = CalcOutcome(still, p), b = CalcOutcome(creeping, p);
  const std::vector<double> d = CalcDivergenceByFeature(p, a, b);
  ASSERT_EQ(d.size(), 9u);
  double total = 0;
  for (const double x : d) total += x;
  EXPECT_NEAR(total, CalcKlDivergence(a.distribution, b.distribution), 1e-12);
  // the region moves down the image relative to the gripper: hand_v and hand_rate_v carry it
  EXPECT_EQ(TaskFeatureName(p, 3), "hand_v");
  EXPECT_EQ(TaskFeatureName(p, 8), "hand_rate_v");
  EXPECT_GT(d[3] + d[8], 0.5 * total);
  EXPECT_NEAR(d[0], 0.0, 1e-12);  // the region relative to its start: the oscillation only
  EXPECT_THROW(CalcDivergenceByFeature(FeatureParams(), a, b), InputError);
}

// A feature's weight scales its share of D; the weights learnt from the successes' spread
// favour what they agree on.
TEST(TaskFeatures, FeatureWeightsScaleAFeaturesShareOfTheDivergence) {
  OutcomeParams p = FeatureParams();
  const auto slip = [](double tau) { return 6 * tau; };
  const ActionRegionTrack still = ShakeTrack(15, 2, 1, kNoSlip, kDry);
  const ActionRegionTrack slipping = ShakeTrack(15, 2, 1, slip, kDry);
  const std::vector<double> equal =
      CalcDivergenceByFeature(p, CalcOutcome(still, p), CalcOutcome(slipping, p));
  // twice the weight on hand_v (feature 3), the others 1
  p.feature_weights = {1, 1, 1, 2, 1, 1, 1};
  const Outcome a = CalcOutcome(still, p), b = CalcOutcome(slipping, p);
  EXPECT_NEAR(a.distribution.sum(), 1.0, 1e-12);
  const std::vector<double> weighted = CalcDivergenceByFeature(p, a, b);
  // the block masses are w_f / Σw: hand_v's share against position_v's at least doubles (a bit
  // more, 2.6, where the kernels' tails meet the smoothing floor ε, which does not scale)
  const double gain = (weighted[3] / weighted[1]) / (equal[3] / equal[1]);
  EXPECT_GE(gain, 2.0);
  EXPECT_LT(gain, 3.0);
  p.feature_weights = {1, 1, 1, 2, 1, 1};  // one short
  EXPECT_THROW(p.Validate(), InputError);
  p.feature_weights = {1, 1, 1, 0, 1, 1, 1};
  EXPECT_THROW(p.Validate(), InputError);

  // successes of one motion that spread in their area only (the region's size varies)
  OutcomeParams q = FeatureParams();
  std::vector<LabelledReplay> replays;
  for (int i = 0; i < 5; ++i) {
    LabelledReplay r;
    r.grasp.id = "g" + std::to_string(i);
    r.success = true;
    ActionRegionTrack t = ShakeTrack(15, 2, 1, kNoSlip, kDry);
    for (size_t k = 0; k < t.states.size(); ++k)
      t.states[k].area_fraction *= 1 + 0.15 * i * t.tau[k],
          t.states[k].area_px *= 1 + 0.15 * i * t.tau[k];
    r.outcome = CalcOutcome(t, q);
    replays.push_back(r);
  }
  const std::vector<double> w = CalcSpreadWeights(q, replays);
  ASSERT_EQ(w.size(), 7u);
  double mean = 0;
  for (const double x : w) mean += x / 7;
  EXPECT_NEAR(mean, 1.0, 1e-12);
  for (int f = 0; f < 7; ++f) {
    if (f != 4) {
      EXPECT_GT(w[f], 2 * w[4]) << f;  // the area weighs least
    }
    EXPECT_LE(w[f] / w[4], 8.0 + 1e-9) << f;  // at most F + 1 times another
  }
  // identical successes do not spread: equal weights
  for (LabelledReplay& r : replays) r.outcome = replays[0].outcome;
  EXPECT_TRUE(CalcSpreadWeights(q, replays).empty());
}

TEST(TaskFeatures, TheTimeResolutionFollowsTheDemonstratedPeriod) {
  // a record whose object shakes at 2 Hz along y after a lift
  scenarios::RolloutRecord record;
  for (int i = 0; i < 150; ++i) {
    scenarios::RolloutFrame f;
    f.t = i / 30.0;
    f.phase = scenarios::Phase::kTask;
    const double lift = std::min(1.0, f.t / 1.0) * 0.12;
    const double shake = f.t > 1.0 ? 0.05 * std::sin(2 * kPi * 2 * (f.t - 1.0)) : 0.0;
    f.X_WO.translation() << 0, shake, lift;
    record.frames.push_back(f);
  }
  const double period = CalcMotionPeriod(record);
  EXPECT_NEAR(period, 0.5, 1.0 / 30 + 1e-9);
  // 4 samples per period over the 4.75 s task
  EXPECT_EQ(ChooseTimeBins(0.5, 4.75), 38);
  EXPECT_EQ(ChooseTimeBins(0, 4.75), 12);  // no oscillation: the minimum
}

TEST(TaskFeatures, BadBandwidthsAreInputErrors) {
  OutcomeParams p = FeatureParams();
  p.hand_bandwidth = 0;
  EXPECT_THROW(p.Validate(), InputError);
  p = FeatureParams();
  p.position_range = 0.001;  // below its bandwidth
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("position"), std::string::npos) << error;
}

}  // namespace
}  // namespace sagat::assessment
