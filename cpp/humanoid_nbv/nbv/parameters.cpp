#include "humanoid_nbv/nbv/parameters.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

std::string lowerCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

constexpr NbvMethod kMethods[] = {NbvMethod::NEWUOA, NbvMethod::BOBYQA,
                                  NbvMethod::COBYLA, NbvMethod::NelderMead,
                                  NbvMethod::Sbplx,  NbvMethod::RandomSampling};

}  // namespace

const char* toString(NbvCriterion criterion) {
  switch (criterion) {
    case NbvCriterion::UnknownVoxels:
      return "unknown_voxels";
    case NbvCriterion::UnknownPixels:
      return "unknown_pixels";
    case NbvCriterion::OcclusionAware:
      return "occlusion_aware";
    case NbvCriterion::UnobservedVoxel:
      return "unobserved_voxel";
    case NbvCriterion::RearSideVoxel:
      return "rear_side_voxel";
    case NbvCriterion::RearSideEntropy:
      return "rear_side_entropy";
    case NbvCriterion::ProximityCount:
      return "proximity_count";
    case NbvCriterion::AverageEntropy:
      return "average_entropy";
    case NbvCriterion::VasquezGomez:
      return "vasquez_gomez";
    case NbvCriterion::Kriegel:
      return "kriegel";
  }
  return "invalid";
}

const char* toString(NbvMethod method) {
  switch (method) {
    case NbvMethod::NEWUOA:
      return "newuoa";
    case NbvMethod::BOBYQA:
      return "bobyqa";
    case NbvMethod::COBYLA:
      return "cobyla";
    case NbvMethod::NelderMead:
      return "nelder_mead";
    case NbvMethod::Sbplx:
      return "sbplx";
    case NbvMethod::RandomSampling:
      return "random_sampling";
  }
  return "invalid";
}

NbvCriterion criterionFromString(const std::string& name) {
  const std::string n = lowerCase(name);
  std::string choices;
  for (int i = 0; i < kCriterionCount; ++i) {
    const auto c = static_cast<NbvCriterion>(i);
    if (n == toString(c)) return c;
    choices += concat(i ? ", " : "", toString(c));
  }
  throw std::invalid_argument(concat("unknown criterion '", name, "' (choose ", choices, ")"));
}

NbvMethod methodFromString(const std::string& name) {
  const std::string n = lowerCase(name);
  for (NbvMethod m : kMethods)
    if (n == toString(m)) return m;
  throw std::invalid_argument(concat("unknown search method '", name,
                                     "' (choose newuoa, bobyqa, cobyla, nelder_mead, sbplx or "
                                     "random_sampling)"));
}

std::vector<Vector6d> NbvParameters::defaultStartOffsets() {
  // (dx, dθz): the current pose, 2 m forward and back, a quarter turn left and right.
  const double rows[5][2] = {{0, 0}, {2.0, 0}, {-2.0, 0}, {0, 1.57}, {0, -1.57}};
  std::vector<Vector6d> out;
  for (const auto& r : rows) {
    Vector6d v = Vector6d::Zero();
    v[0] = r[0];
    v[5] = r[1];
    out.push_back(v);
  }
  return out;
}

namespace {
std::vector<std::pair<NbvCriterion, std::string>> criterionChoices() {
  std::vector<std::pair<NbvCriterion, std::string>> out;
  for (int i = 0; i < kCriterionCount; ++i) {
    const auto c = static_cast<NbvCriterion>(i);
    out.emplace_back(c, toString(c));
  }
  return out;
}
}  // namespace

const OptionTable<NbvParameters>& NbvParameters::table() {
  using P = NbvParameters;
  using R = OptionRange;
  static const OptionTable<P> t = [] {
    OptionTable<P> t("NbvParameters", "nbv",
                     "Every parameter of the next-best-view step (paper §II-B to §II-E): the "
                     "weights and shapes of the terms of f_e (eq. 13) and the search settings.");
    t.real("lambda_z", &P::lambdaZ, "", R::atLeast(0), "λz: weight of K_Cz (height range, eq. 1).")
        .real("lambda_x", &P::lambdaX, "", R::atLeast(0), "λx: weight of K_Θx (roll range, eq. 3).")
        .real("lambda_y", &P::lambdaY, "", R::atLeast(0),
              "λy: weight of K_Θy (pitch range, eq. 4).")
        .real("lambda_d", &P::lambdaD, "", R::atLeast(0),
              "λd: weight of K_d (minimum distance, eq. 2).")
        .real("lambda_l", &P::lambdaL, "", R::atLeast(0),
              "λl: weight of K_l (landmarks, eq. 10-11).")
        .real("lambda_f", &P::lambdaF, "", R::atLeast(0),
              "λf: weight of K_f (forbidden poses, eq. 12).")
        .real("lambda_n", &P::lambdaN, "", R::atLeast(0),
              "λn: weight of N_uv (or of the unknown pixels).")
        .real("lambda_p", &P::lambdaP, "", R::any(),
              "λp: smoothing, not in the paper (0 = eq. 13): f_e also subtracts λp × the "
              "unknown pixel count in the voxel criterion.")
        .real("z_min", &P::zMin, "m", R::any(), "C_zmin: lowest camera height (eq. 1).")
        .real("z_max", &P::zMax, "m", R::any(), "C_zmax: highest camera height (eq. 1).")
        .real("z_scale", &P::zScale, "m", R::above(0), "s_z: K_Cz = (violation / s_z)².")
        .real("roll_min", &P::rollMin, "rad", R::any(), "Θ_cxmin (eq. 3).")
        .real("roll_max", &P::rollMax, "rad", R::any(), "Θ_cxmax (eq. 3).")
        .real("roll_scale", &P::rollScale, "rad", R::above(0), "s_x: normalising scale of K_Θx.")
        .real("pitch_min", &P::pitchMin, "rad", R::any(),
              "Θ_cymin (eq. 4; positive pitch looks down).")
        .real("pitch_max", &P::pitchMax, "rad", R::any(), "Θ_cymax (eq. 4).")
        .real("pitch_scale", &P::pitchScale, "rad", R::above(0), "s_y: normalising scale of K_Θy.")
        .real("d_min", &P::dMin, "m", R::atLeast(0),
              "d_min: closest a non-free voxel may be, for stereo matching (eq. 2).")
        .real("beta", &P::beta, "", R::atLeast(0), "β: slope of the normal sigmoid ln_i (eq. 8).")
        .real("phi", &P::phi, "", R::any(), "φ: ln_i = ½ where C_view·N_i = −φ (eq. 8).")
        .real("eta", &P::eta, "", R::atLeast(0),
              "η: reward per landmark beyond Nlm_min (eq. 10), in units of λl.")
        .real("nlm_min", &P::nlmMin, "", R::above(0),
              "Nlm_min: landmarks to keep visible (eq. 9, 11).")
        .real("delta", &P::delta, "1/(m + rad)", R::atLeast(0),
              "δ: sensitivity of K_f = exp(−δ·D_fp) (eq. 12).")
        .choice("criterion", &P::criterion, criterionChoices(),
                "What the unknown term of f_e counts: distinct unknown voxels N_uv (this "
                "paper), pixels showing an unknown voxel (the earlier surface criterion), or an "
                "information-gain metric (docs/information_gain.md; needs its counter).")
        .choice("method", &P::method,
                {{NbvMethod::NEWUOA, "newuoa"},
                 {NbvMethod::BOBYQA, "bobyqa"},
                 {NbvMethod::COBYLA, "cobyla"},
                 {NbvMethod::NelderMead, "nelder_mead"},
                 {NbvMethod::Sbplx, "sbplx"},
                 {NbvMethod::RandomSampling, "random_sampling"}},
                "Local method of each search run (§II-E: NEWUOA), or seeded random sampling.")
        .flag("bobyqa_bounds", &P::bobyqaBounds,
              "BOBYQA only: bound each run by [z_min, z_max], [roll_min, roll_max], [pitch_min, "
              "pitch_max] (start clamped into the box); off: every variable free.")
        .real("position_scale", &P::positionScale, "m", R::above(0), "m per scaled unit.")
        .real("angle_scale", &P::angleScale, "rad", R::above(0), "rad per scaled unit.")
        .real("initial_radius", &P::initialRadius, "scaled units", R::above(0),
              "Initial trust radius / simplex step.")
        .real("final_radius", &P::finalRadius, "scaled units", R::above(0),
              "Final radius (NLopt xtol_abs); smaller radii spend evaluations on N_uv's plateaus.")
        .real("function_tolerance", &P::functionTolerance, "", R::atLeast(0),
              "NLopt ftol_abs on f_e (0 disables).")
        .integer("max_evaluations_per_run", &P::maxEvaluationsPerRun, "", R::atLeast(1),
                 "NLopt maxeval of one local run.")
        .integer("max_restarts", &P::maxRestarts, "", R::atLeast(0),
                 "Runs per start after the first, restarting from the last optimum.")
        .real("position_agreement", &P::positionAgreement, "m", R::above(0),
              "Two successive runs agree: every |Δx,y,z| ≤ this.")
        .real("angle_agreement", &P::angleAgreement, "rad", R::above(0),
              "... and every wrapped |Δθ| ≤ this.")
        .poseList("start_offsets", &P::startOffsets,
                  "Starting poses: offsets (dx, dy, dz, dθx, dθy, dθz) added to the current "
                  "camera pose, the position offset in the current camera's yaw frame (dx along "
                  "the horizontal view direction, dy to its left, dz up); at least one.")
        .integer("random_samples", &P::randomSamples, "", R::atLeast(1),
                 "Evaluation budget of random sampling.")
        .real("random_position_radius", &P::randomPositionRadius, "m", R::atLeast(0),
              "Random sampling: x, y uniform within ± this of the current position.")
        .seed("seed", &P::seed, "Random sampling seed (any 64-bit value).")
        .check([](const P& p) {
          requireArg(p.zMin <= p.zMax, "nbv.z_min (", p.zMin, ") must be ≤ nbv.z_max (", p.zMax,
                     ")");
          requireArg(p.rollMin <= p.rollMax, "nbv.roll_min (", p.rollMin,
                     ") must be ≤ nbv.roll_max (", p.rollMax, ")");
          requireArg(p.pitchMin <= p.pitchMax, "nbv.pitch_min (", p.pitchMin,
                     ") must be ≤ nbv.pitch_max (", p.pitchMax, ")");
          requireArg(p.finalRadius <= p.initialRadius, "nbv.final_radius (", p.finalRadius,
                     ") must be ≤ nbv.initial_radius (", p.initialRadius, ")");
          requireArg(!p.startOffsets.empty(), "nbv.start_offsets must hold at least one offset");
        });
    return t;
  }();
  return t;
}

void NbvParameters::validate() const { table().validate(*this); }

std::string NbvParameters::toString() const { return table().toString(*this); }

bool NbvParameters::operator==(const NbvParameters& other) const {
  return table().equal(*this, other);
}

}  // namespace hnbv
