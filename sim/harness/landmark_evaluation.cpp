#include "landmark_evaluation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "landmarks/landmark_corners.h"
#include "landmarks/mask_quad.h"
#include "random.h"
#include "simulated_stereo_camera.h"
#include "world_generator.h"

namespace comap::sim {

using namespace master::landmarks;

namespace {

const char* kClasses[] = {"door", "fire_extinguisher"};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double t = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - t) + v[i + 1] * t : v[i];
}

nlohmann::json stats(const std::vector<double>& v) {
  nlohmann::json j;
  j["count"] = v.size();
  if (v.empty()) {
    j["median"] = nullptr;
    j["p95"] = nullptr;
    return j;
  }
  j["median"] = quantile(v, 0.5);
  j["p95"] = quantile(v, 0.95);
  return j;
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  return inter <= 0 ? 0.0 : inter / (a.area() + b.area() - inter);
}

bool countable(const LandmarkTruth& t, double min_visibility) {
  return t.visible_left >= min_visibility && t.visible_right >= min_visibility;
}

std::vector<RenderedStereo> render_frames(const World& world, int n, std::uint64_t seed,
                                          const StereoRig& rig,
                                          std::vector<double>* render_ms = nullptr) {
  std::vector<RenderedStereo> frames;
  const auto poses = landmark_survey_poses(world, n, seed);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    RenderOptions ro;
    // Day, day, night, night, ...: the survey poses take the landmarks in turn, so plain
    // alternation would show each landmark in one lighting only.
    ro.lighting = i % 4 < 2 ? Lighting::day : Lighting::night;
    const auto t = std::chrono::steady_clock::now();
    frames.push_back(render_stereo(world, rig, poses[i], ro, derive_seed(seed, i)));
    if (render_ms)
      render_ms->push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
  }
  return frames;
}

}  // namespace

std::vector<LabelledExample> examples_from_frame(const RenderedStereo& frame,
                                                 const LandmarkExtractorOptions& options,
                                                 double min_visibility, const World* world) {
  std::vector<LabelledExample> out;
  const Preprocessed pre = preprocess(frame.left, options.preprocess);
  const Segmentation seg = grow_regions(pre, options.regions);
  for (const auto& t : frame.truth) {
    if (!countable(t, min_visibility) || t.box_left.area() <= 0) continue;
    LabelledExample label;
    label.landmark_class = t.landmark_class;
    label.shape = t.landmark_class == "door" ? Shape::rectangle : Shape::cylinder;
    label.size = t.size;
    label.bottom_height = t.centre_world.z() - t.size.y() / 2;
    // The door's handle as the world places it (world.cpp): near the latch edge of a single
    // leaf, either side of the meeting edge of a double door (the nearer vertical edge then
    // being the door's own).
    if (t.landmark_class == "door") {
      label.handle = Eigen::Vector2d(std::min(Door::kHandleHeight, 0.6 * t.size.y()), 0.12);
      if (world) {
        const Door& d = world->spec().doors[t.element];
        const double inset =
            d.leaves == 2 ? d.width / 2 - Door::kLeafGap / 2 - d.handle_inset() : d.handle_inset();
        label.handle = Eigen::Vector2d(d.handle_height, inset);
      }
    }
    if (auto e = observe_example(seg, t.box_left, label)) out.push_back(*e);
  }
  return out;
}

LandmarkKnowledge learn_from_sim(const World& world, const SimLearningOptions& o,
                                 int* examples_used) {
  const StereoRig rig;
  std::vector<LabelledExample> examples;
  for (const auto& f : render_frames(world, o.frames, derive_seed(o.seed, 0x1ea2), rig)) {
    auto e = examples_from_frame(f, o.extractor, 0.9, &world);
    examples.insert(examples.end(), e.begin(), e.end());
  }
  if (examples_used) *examples_used = static_cast<int>(examples.size());
  return learn_from_examples(examples, o.learning);
}

namespace {

struct ClassCounts {
  int tp = 0, fp = 0, fn = 0, truths = 0, partial_accepted = 0;
  int truths_2_8 = 0, tp_2_8 = 0;  // landmarks 2-8 m away (the survey's range)
  std::vector<double> centre_err, centre_err_2_8, width_err, height_err, normal_err_deg;
};

bool in_survey_range(const LandmarkTruth& t) { return t.distance >= 2.0 && t.distance <= 8.0; }

const CornerMethod kCornerMethods[] = {CornerMethod::sojka, CornerMethod::shi_tomasi,
                                       CornerMethod::harris};

// The truth's leaf corners that the left camera sees: in the image, and no surface in front
// of a point just inside the leaf from the corner, a few millimetres in front of it.
std::array<bool, 4> visible_corners(const World& world, const RenderedStereo& f,
                                    const LandmarkTruth& t, const cv::Size& image) {
  std::array<bool, 4> seen{};
  const Eigen::Vector3d eye = f.T_world_left.translation();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& tc = t.corners_left_px[i];
    if (!(tc.x() >= 3 && tc.y() >= 3 && tc.x() < image.width - 3 && tc.y() < image.height - 3))
      continue;
    const Eigen::Vector3d p = t.corners_world[i] +
                              0.02 * (t.centre_world - t.corners_world[i]).normalized() +
                              0.005 * t.normal_world;
    const Eigen::Vector3d ray = p - eye;
    const auto hit = world.raycast(eye, ray.normalized(), ray.norm() + 0.05);
    seen[i] = !hit || hit->distance > ray.norm() - 0.02;
  }
  return seen;
}

// What the world has where a false positive was seen (true pose, the truth this uses): the
// most common of the surfaces hit through 5 points of its box (centre and the centres of
// its quarters), named by kind, a wall's decal type, furniture by its name's stem, doors
// with their leaves and glazing. For telling what the classifier takes for a landmark.
std::string surface_under(const World& world, const Eigen::Isometry3d& T_world_left,
                          const cv::Rect& box) {
  const StereoRig rig;
  std::map<std::string, int> votes;
  const double fx[5] = {0.5, 0.25, 0.75, 0.25, 0.75}, fy[5] = {0.5, 0.25, 0.25, 0.75, 0.75};
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d ray = T_world_left.linear() * rig.camera.ray(box.x + fx[i] * box.width,
                                                                       box.y + fy[i] * box.height);
    const auto hit = world.raycast(T_world_left.translation(), ray.normalized(), 40.0);
    std::string name = "nothing";
    if (hit) {
      name = to_string(hit->kind);
      const WorldSpec& s = world.spec();
      if (hit->decal >= 0) {
        name += std::string(" ") + to_string(s.decals[hit->decal].type);
      } else if (hit->kind == SurfaceKind::furniture) {
        const std::string& n = s.furniture[hit->element].name;
        name += " " + n.substr(0, n.find('-'));
      } else if (hit->kind == SurfaceKind::door_leaf || hit->kind == SurfaceKind::door_frame) {
        const Door& d = s.doors[hit->element];
        if (d.leaves == 2) name += " double";
        if (d.glazed) name += " glazed";
      }
    }
    ++votes[name];
  }
  return std::max_element(votes.begin(), votes.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

// Accumulates the scores of frames against their truth; report() writes them as JSON.
class Scoreboard {
  using SurfaceTally = std::map<std::string, std::map<std::string, int>>;

 public:
  Scoreboard(const World& world, const EvaluationOptions& options)
      : world_(world), options_(options) {}

  void score_frame(std::size_t frame_index, const RenderedStereo& f,
                   const LandmarkExtraction& res) {
    (f.lighting == Lighting::day ? day_frames_ : night_frames_)++;
    const std::size_t misses_before = misses_.size(), fps_before = false_positives_.size();
    record_timings(res);
    for (const auto& r : res.rejected) rejections_[r.reason]++;
    count_truths(f);
    cv::Mat grey;
    cv::cvtColor(f.left, grey, cv::COLOR_BGR2GRAY);
    std::vector<bool> truth_used(f.truth.size(), false);
    for (const DetectedLandmark& d : res.landmarks) {
      const int best = best_match(d, f, truth_used);
      if (best < 0) {
        record_false_positive(frame_index, d, f, fp_surfaces_);
        continue;
      }
      truth_used[best] = true;
      score_hit(frame_index, f, d, f.truth[best], grey);
    }
    for (std::size_t ti = 0; ti < f.truth.size(); ++ti)
      if (!truth_used[ti] && countable(f.truth[ti], options_.min_visibility))
        record_miss(frame_index, f.truth[ti], res);
    if (options_.on_error_frame &&
        (misses_.size() > misses_before || false_positives_.size() > fps_before)) {
      nlohmann::json errors = nlohmann::json::array();
      for (std::size_t i = misses_before; i < misses_.size(); ++i) errors.push_back(misses_[i]);
      for (std::size_t i = fps_before; i < false_positives_.size(); ++i)
        errors.push_back(false_positives_[i]);
      options_.on_error_frame(f, res, errors);
    }
  }

  // A frame in which no landmark is seen at all: every detection is a false positive.
  void score_free_frame(std::size_t frame_index, const RenderedStereo& f,
                        const LandmarkExtraction& res) {
    ++free_frames_;
    record_timings(res);
    const std::size_t fps_before = false_positives_.size();
    for (const DetectedLandmark& d : res.landmarks) {
      ++free_fp_[d.landmark_class];
      record_false_positive(frame_index, d, f, free_fp_surfaces_);
      --counts_[d.landmark_class].fp;  // counted per free frame, not against precision
    }
    if (options_.on_error_frame && false_positives_.size() > fps_before) {
      nlohmann::json errors = nlohmann::json::array();
      for (std::size_t i = fps_before; i < false_positives_.size(); ++i)
        errors.push_back(false_positives_[i]);
      options_.on_error_frame(f, res, errors);
    }
  }

  // Adds another world's scores (for pooled figures).
  void merge(const Scoreboard& o) {
    for (const auto& [name, c] : o.counts_) {
      ClassCounts& m = counts_[name];
      m.tp += c.tp;
      m.fp += c.fp;
      m.fn += c.fn;
      m.truths += c.truths;
      m.partial_accepted += c.partial_accepted;
      m.truths_2_8 += c.truths_2_8;
      m.tp_2_8 += c.tp_2_8;
      for (auto [dst, src] :
           {std::pair{&m.centre_err, &c.centre_err},
            std::pair{&m.centre_err_2_8, &c.centre_err_2_8}, std::pair{&m.width_err, &c.width_err},
            std::pair{&m.height_err, &c.height_err},
            std::pair{&m.normal_err_deg, &c.normal_err_deg}})
        dst->insert(dst->end(), src->begin(), src->end());
    }
    for (const auto& [k, v] : o.free_fp_) free_fp_[k] += v;
    for (const auto& [k, v] : o.fp_surfaces_)
      for (const auto& [surface, n] : v) fp_surfaces_[k][surface] += n;
    for (const auto& [k, v] : o.free_fp_surfaces_)
      for (const auto& [surface, n] : v) free_fp_surfaces_[k][surface] += n;
    for (const auto& [k, v] : o.lost_at_)
      for (const auto& [where, n] : v) lost_at_[k][where] += n;
    for (const auto& [k, v] : o.rejections_) rejections_[k] += v;
    for (const auto& [k, v] : o.stage_ms_)
      stage_ms_[k].insert(stage_ms_[k].end(), v.begin(), v.end());
    for (const auto& [k, v] : o.corner_err_)
      corner_err_[k].insert(corner_err_[k].end(), v.begin(), v.end());
    for (const auto& [k, v] : o.corner_found_) corner_found_[k] += v;
    for (const auto& [k, v] : o.corner_total_) corner_total_[k] += v;
    free_frames_ += o.free_frames_;
    day_frames_ += o.day_frames_;
    night_frames_ += o.night_frames_;
  }

  void report(nlohmann::json& out) {
    out["day_frames"] = day_frames_;
    out["night_frames"] = night_frames_;
    out["landmark_free_frames"] = free_frames_;
    out["classes"] = class_report();
    out["corner_error_px"] = corner_report();
    out["stages"] = stage_report();
    out["rejections"] = rejections_;
    if (!options_.details) return;
    out["false_positive_detail"] = false_positives_;
    out["missed_detail"] = misses_;
    out["true_positive_detail"] = hits_;
  }

 private:
  void record_timings(const LandmarkExtraction& res) {
    stage_ms_["preprocess"].push_back(res.timings.preprocess);
    stage_ms_["dense_stereo"].push_back(res.timings.dense_stereo);
    stage_ms_["regions"].push_back(res.timings.regions);
    stage_ms_["classify"].push_back(res.timings.classify);
    stage_ms_["corners"].push_back(res.timings.corners);
    stage_ms_["extraction"].push_back(res.timings.extraction());
    stage_ms_["pipeline"].push_back(res.timings.total);
  }

  void count_truths(const RenderedStereo& f) {
    for (const auto& t : f.truth)
      if (countable(t, options_.min_visibility)) {
        counts_[t.landmark_class].truths++;
        if (in_survey_range(t)) counts_[t.landmark_class].truths_2_8++;
      }
  }

  // The unused truth of the detection's class with the largest box overlap >= match_iou.
  int best_match(const DetectedLandmark& d, const RenderedStereo& f,
                 const std::vector<bool>& truth_used) const {
    int best = -1;
    double best_iou = options_.match_iou;
    for (std::size_t ti = 0; ti < f.truth.size(); ++ti) {
      if (truth_used[ti] || f.truth[ti].landmark_class != d.landmark_class) continue;
      const double v = iou(d.box_left, f.truth[ti].box_left);
      if (v >= best_iou) {
        best_iou = v;
        best = static_cast<int>(ti);
      }
    }
    return best;
  }

  void record_false_positive(std::size_t frame_index, const DetectedLandmark& d,
                             const RenderedStereo& f, SurfaceTally& tally) {
    ++counts_[d.landmark_class].fp;
    ++tally[d.landmark_class][surface_under(world_, f.T_world_left, d.box_left)];
    if (!options_.details && !options_.on_error_frame) return;
    false_positives_.push_back(
        {{"frame", frame_index},
         {"class", d.landmark_class},
         {"box", {d.box_left.x, d.box_left.y, d.box_left.width, d.box_left.height}},
         {"size", {d.size.x(), d.size.y()}},
         {"distance", d.distance}});
  }

  void score_hit(std::size_t frame_index, const RenderedStereo& f, const DetectedLandmark& d,
                 const LandmarkTruth& t, const cv::Mat& grey) {
    ClassCounts& cc = counts_[d.landmark_class];
    if (!countable(t, options_.min_visibility)) {
      ++cc.partial_accepted;  // a real landmark, but seen less than required
      return;
    }
    ++cc.tp;
    if (in_survey_range(t)) ++cc.tp_2_8;
    const double e = (d.centre_world - t.centre_world).norm();
    cc.centre_err.push_back(e);
    if (in_survey_range(t)) cc.centre_err_2_8.push_back(e);
    const Eigen::Vector3d eye = f.T_world_left.translation();
    if (options_.details)
      hits_.push_back(
          {{"frame", frame_index},
           {"class", d.landmark_class},
           {"element", t.element},
           {"distance", t.distance},
           {"centre_error", e},
           {"range_error", (d.centre_world - eye).norm() - (t.centre_world - eye).norm()},
           {"size", {d.size.x(), d.size.y()}},
           {"surroundings", d.surroundings_used}});
    cc.width_err.push_back(std::abs(d.size.x() - t.size.x()));
    cc.height_err.push_back(std::abs(d.size.y() - t.size.y()));
    cc.normal_err_deg.push_back(
        std::acos(std::clamp(d.normal_world.dot(t.normal_world), -1.0, 1.0)) * 180.0 / M_PI);
    if (d.landmark_class == "door") score_corners(f, d, t, grey);
  }

  // Corners of the same region by each detector, and the region outline's quad, against the
  // truth's leaf corners the left camera sees.
  void score_corners(const RenderedStereo& f, const DetectedLandmark& d, const LandmarkTruth& t,
                     const cv::Mat& grey) {
    const std::array<bool, 4> seen = visible_corners(world_, f, t, grey.size());
    auto score = [&](const std::string& method, int i, bool found, const auto& px) {
      if (!seen[i]) return;
      corner_total_[method]++;
      if (!found) return;
      corner_found_[method]++;
      const Eigen::Vector2d& tc = t.corners_left_px[i];
      corner_err_[method].push_back(std::hypot(px.x - tc.x(), px.y - tc.y()));
    };
    for (CornerMethod m : kCornerMethods) {
      std::array<bool, 4> found{};
      const auto px = landmark_corners(grey, d, m, options_.extractor, &found);
      for (int i = 0; i < 4; ++i) score(to_string(m), i, found[i], px[i]);
    }
    const auto quad = mask_quad(d.mask, d.mask_roi.tl());
    for (int i = 0; i < 4; ++i) score("region_outline", i, true, quad[i]);
  }

  // A missed truth and where it was lost: no region of its outline, no candidate, or the
  // rejection of the candidate that overlaps it most.
  void record_miss(std::size_t frame_index, const LandmarkTruth& t, const LandmarkExtraction& res) {
    counts_[t.landmark_class].fn++;
    std::string lost = "segmentation";
    double best_region = 0.0;
    for (const cv::Rect& b : res.region_boxes)
      best_region = std::max(best_region, iou(b, t.box_left));
    if (best_region >= 0.5) lost = "prefilter (colour, fill, size)";
    double best_rej = 0.5;
    const RejectedCandidate* candidate = nullptr;
    for (const auto& r : res.rejected)
      if (iou(r.box, t.box_left) >= best_rej) {
        best_rej = iou(r.box, t.box_left);
        lost = r.reason;
        candidate = &r;
      }
    nlohmann::json miss = {
        {"frame", frame_index},
        {"lost_at", lost},
        {"region_iou", best_region},
        {"class", t.landmark_class},
        {"element", t.element},
        {"distance", t.distance},
        {"size", {t.size.x(), t.size.y()}},
        {"visible", {t.visible_left, t.visible_right}},
        {"box", {t.box_left.x, t.box_left.y, t.box_left.width, t.box_left.height}}};
    if (candidate && candidate->distance > 0)  // what the extractor measured of it
      miss["candidate"] = {{"size", {candidate->size.x(), candidate->size.y()}},
                           {"distance", candidate->distance}};
    ++lost_at_[t.landmark_class][lost];
    if (options_.details || options_.on_error_frame) misses_.push_back(std::move(miss));
  }

  nlohmann::json class_report() {
    nlohmann::json classes;
    auto ratio = [](int num, int den) {
      return den > 0 ? nlohmann::json(static_cast<double>(num) / den) : nlohmann::json(nullptr);
    };
    for (const char* name : kClasses) {
      const ClassCounts& c = counts_[name];
      nlohmann::json j;
      j["truths"] = c.truths;
      j["true_positives"] = c.tp;
      j["false_positives"] = c.fp;
      j["missed"] = c.fn;
      j["accepted_below_visibility"] = c.partial_accepted;
      j["precision"] = ratio(c.tp, c.tp + c.fp);
      j["recall"] = ratio(c.tp, c.truths);
      j["truths_2_8m"] = c.truths_2_8;
      j["recall_2_8m"] = ratio(c.tp_2_8, c.truths_2_8);
      j["centre_error_m"] = stats(c.centre_err);
      j["centre_error_2_8m_m"] = stats(c.centre_err_2_8);
      j["width_error_m"] = stats(c.width_err);
      j["height_error_m"] = stats(c.height_err);
      j["normal_error_deg"] = stats(c.normal_err_deg);
      const auto fp_free = free_fp_.find(name);
      const int n_free = fp_free == free_fp_.end() ? 0 : fp_free->second;
      j["false_positives_landmark_free"] = n_free;
      j["false_positive_surfaces"] = fp_surfaces_[name];
      j["false_positive_surfaces_landmark_free"] = free_fp_surfaces_[name];
      j["missed_at"] = lost_at_[name];
      j["false_positives_per_landmark_free_frame"] =
          free_frames_ > 0 ? nlohmann::json(static_cast<double>(n_free) / free_frames_)
                           : nlohmann::json(nullptr);
      classes[name] = j;
    }
    return classes;
  }

  nlohmann::json corner_report() {
    nlohmann::json corners;
    for (const auto& [name, errs] : corner_err_) {
      nlohmann::json j = stats(errs);
      j["found"] = corner_found_[name];
      j["truth_corners"] = corner_total_[name];
      corners[name] = j;
    }
    for (CornerMethod m : kCornerMethods)
      if (!corners.contains(to_string(m))) corners[to_string(m)] = stats({});
    return corners;
  }

  nlohmann::json stage_report() const {
    nlohmann::json timing;
    for (const auto& [stage, v] : stage_ms_) {
      double sum = 0;
      for (double x : v) sum += x;
      const double mean = v.empty() ? 0.0 : sum / v.size();
      timing[stage] = {{"mean_ms", mean},
                       {"p95_ms", quantile(v, 0.95)},
                       {"fps", mean > 0 ? nlohmann::json(1000.0 / mean) : nlohmann::json(nullptr)}};
    }
    return timing;
  }

  const World& world_;
  const EvaluationOptions& options_;
  std::map<std::string, ClassCounts> counts_;
  std::map<std::string, std::vector<double>> corner_err_;
  std::map<std::string, int> corner_found_, corner_total_;
  std::map<std::string, std::vector<double>> stage_ms_;
  std::map<std::string, int> rejections_;
  nlohmann::json false_positives_ = nlohmann::json::array();
  nlohmann::json misses_ = nlohmann::json::array();
  nlohmann::json hits_ = nlohmann::json::array();
  std::map<std::string, int> free_fp_;
  // Per class, what the world has under its false positives (surface_under), in survey
  // frames and in landmark-free ones.
  SurfaceTally fp_surfaces_, free_fp_surfaces_;
  SurfaceTally lost_at_;  // per class, where its misses were lost (record_miss)
  int day_frames_ = 0, night_frames_ = 0, free_frames_ = 0;
};

}  // namespace

namespace {

// The pose the extractor is given: the true one pitched and lifted by the pose error, signs
// drawn per frame.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T_world_left, const PoseError& e,
                            std::uint64_t seed) {
  if (e.pitch_deg == 0.0 && e.height_m == 0.0) return T_world_left;
  Rng rng(seed);
  const double sp = rng.uniform() < 0.5 ? -1.0 : 1.0, sh = rng.uniform() < 0.5 ? -1.0 : 1.0;
  Eigen::Isometry3d T = T_world_left;
  T.linear() = T_world_left.linear() *
               Eigen::AngleAxisd(sp * e.pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX())
                   .toRotationMatrix();
  T.translation().z() += sh * e.height_m;
  return T;
}

// Renders and scores the survey frames and the landmark-free frames of one world, one frame
// at a time (200 frame pairs would hold ~370 MB).
void score_world(const World& world, const LandmarkExtractor& extractor, const EvaluationOptions& o,
                 Scoreboard& scores, std::vector<double>& render_ms, int& survey_frames) {
  const StereoRig rig;
  const std::uint64_t seed = derive_seed(o.seed, 0xe7a1);
  const auto poses = landmark_survey_poses(world, o.frames, seed);
  const auto free_poses = landmark_free_poses(world, o.free_frames, derive_seed(seed, 0xf7));
  survey_frames = static_cast<int>(poses.size());
  const std::size_t n = poses.size() + free_poses.size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool free = i >= poses.size();
    RenderOptions ro;
    // Day, day, night, night, ...: the survey poses take the landmarks in turn, so plain
    // alternation would show each landmark in one lighting only.
    ro.lighting = i % 4 < 2 ? Lighting::day : Lighting::night;
    const auto t = std::chrono::steady_clock::now();
    const RenderedStereo f = render_stereo(
        world, rig, free ? free_poses[i - poses.size()] : poses[i], ro, derive_seed(seed, i));
    render_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    camera::StereoFrame input = stereo_frame_of(f, rig);
    input.T_world_left = perturbed(f.T_world_left, o.pose_error, derive_seed(seed, 0x9e00 + i));
    const LandmarkExtraction res = extractor.extract(input);
    if (free)
      scores.score_free_frame(i, f, res);
    else
      scores.score_frame(i, f, res);
  }
}

}  // namespace

nlohmann::json evaluate_landmarks(const World& world, const EvaluationOptions& o,
                                  const LandmarkKnowledge* given) {
  LandmarkKnowledge knowledge;
  int learned_examples = 0;
  if (given)
    knowledge = *given;
  else
    knowledge = learn_from_sim(world, o.learning, &learned_examples);
  knowledge.min_visibility = o.min_visibility;
  const LandmarkExtractor extractor(knowledge, o.extractor);
  const StereoRig rig;
  std::vector<double> render_ms;
  Scoreboard scores(world, o);
  int survey_frames = 0;
  score_world(world, extractor, o, scores, render_ms, survey_frames);

  nlohmann::json report;
  report["frames"] = survey_frames;
  report["pose_error"] = {{"pitch_deg", o.pose_error.pitch_deg},
                          {"height_m", o.pose_error.height_m}};
  report["seed"] = o.seed;
  report["image_size"] = {rig.camera.width, rig.camera.height};
  report["opencv_threads"] = cv::getNumThreads();
  report["min_visibility"] = o.min_visibility;
  report["knowledge"] = given ? nlohmann::json("given")
                              : nlohmann::json({{"learned_frames", o.learning.frames},
                                                {"learned_examples", learned_examples}});
  report["render_ms_mean"] = render_ms.empty() ? 0.0 : quantile(render_ms, 0.5);
  scores.report(report);
  return report;
}

std::string SeedRange::text() const {
  return first == last ? std::to_string(first) : std::to_string(first) + "-" + std::to_string(last);
}

SeedRange parse_seed_range(const std::string& text, const std::string& what) {
  const auto bad = [&] {
    return std::invalid_argument(what + ": '" + text + "' is not a seed range (A or A-B, A <= B)");
  };
  const auto number = [&](const std::string& t) {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) throw bad();
    try {
      return static_cast<std::uint64_t>(std::stoull(t));
    } catch (const std::exception&) {
      throw bad();
    }
  };
  SeedRange r;
  const auto dash = text.find('-');
  r.first = number(text.substr(0, dash));
  r.last = dash == std::string::npos ? r.first : number(text.substr(dash + 1));
  if (r.last < r.first) throw bad();
  return r;
}

LandmarkKnowledge learn_from_generated_worlds(const SeedRange& seeds, int frames,
                                              const SimLearningOptions& o, int* examples_used) {
  const StereoRig rig;
  std::vector<LabelledExample> examples;
  for (std::uint64_t ws = seeds.first; ws <= seeds.last; ++ws) {
    const World world(generate_world(ws));
    const std::uint64_t seed = derive_seed(derive_seed(o.seed, 0x1ea2), ws);
    const auto poses = landmark_survey_poses(world, frames, seed);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      RenderOptions ro;
      ro.lighting = i % 4 < 2 ? Lighting::day : Lighting::night;
      const RenderedStereo f = render_stereo(world, rig, poses[i], ro, derive_seed(seed, i));
      auto e = examples_from_frame(f, o.extractor, 0.9, &world);
      examples.insert(examples.end(), e.begin(), e.end());
    }
    if (ws == seeds.last) break;  // the range may end at the largest seed
  }
  if (examples_used) *examples_used = static_cast<int>(examples.size());
  return learn_from_examples(examples, o.learning);
}

namespace {

// The headline figures of one class report.
nlohmann::json summary_of(const nlohmann::json& classes) {
  nlohmann::json out;
  for (const char* name : kClasses) {
    const auto& c = classes[name];
    out[name] = {
        {"truths", c["truths"]},
        {"precision", c["precision"]},
        {"recall", c["recall"]},
        {"recall_2_8m", c["recall_2_8m"]},
        {"centre_error_median_m", c["centre_error_m"]["median"]},
        {"false_positives_per_landmark_free_frame", c["false_positives_per_landmark_free_frame"]},
        {"false_positive_surfaces", c["false_positive_surfaces"]},
        {"false_positive_surfaces_landmark_free", c["false_positive_surfaces_landmark_free"]},
        {"missed_at", c["missed_at"]}};
  }
  return out;
}

// The mean recall over the classes the world has truths of (1 when it has none).
double mean_recall(const nlohmann::json& classes) {
  double sum = 0.0;
  int n = 0;
  for (const char* name : kClasses)
    if (classes[name]["recall"].is_number()) {
      sum += classes[name]["recall"].get<double>();
      ++n;
    }
  return n > 0 ? sum / n : 1.0;
}

}  // namespace

nlohmann::json evaluate_on_generated_worlds(const WorldsEvaluationOptions& o,
                                            const LandmarkKnowledge* given) {
  if (!given && !o.learn) throw std::invalid_argument("no knowledge given and no learning worlds");
  if (o.learn && o.learn->overlaps(o.score))
    throw std::invalid_argument("learning worlds " + o.learn->text() + " overlap scoring worlds " +
                                o.score.text() + ": a score must come from worlds not learned on");
  LandmarkKnowledge knowledge;
  int learned_examples = 0;
  if (given)
    knowledge = *given;
  else
    knowledge = learn_from_generated_worlds(*o.learn, o.learn_frames, o.per_world.learning,
                                            &learned_examples);
  knowledge.min_visibility = o.per_world.min_visibility;
  const LandmarkExtractor extractor(knowledge, o.per_world.extractor);

  EvaluationOptions per_world = o.per_world;
  per_world.details = false;
  per_world.on_error_frame = nullptr;
  std::map<std::string, std::unique_ptr<Scoreboard>> families;
  std::unique_ptr<Scoreboard> pooled;
  nlohmann::json worlds = nlohmann::json::array();
  std::vector<double> render_ms;
  nlohmann::json worst;
  double worst_score = 1e9;
  for (std::uint64_t ws = o.score.first;; ++ws) {
    const World world(generate_world(ws));
    Scoreboard scores(world, per_world);
    int survey = 0;
    per_world.seed = derive_seed(o.per_world.seed, ws);
    if (o.on_error_frame)
      per_world.on_error_frame = [&o, ws](const RenderedStereo& f, const LandmarkExtraction& r,
                                          const nlohmann::json& errors) {
        o.on_error_frame(ws, f, r, errors);
      };
    score_world(world, extractor, per_world, scores, render_ms, survey);
    nlohmann::json r;
    scores.report(r);
    const std::string family = to_string(generated_layout(ws));
    nlohmann::json entry = {{"world_seed", ws},
                            {"name", world.spec().name},
                            {"layout", family},
                            {"doors", world.spec().doors.size()},
                            {"extinguishers", world.spec().extinguishers.size()},
                            {"frames", survey},
                            {"landmark_free_frames", r["landmark_free_frames"]},
                            {"classes", summary_of(r["classes"])},
                            {"rejections", r["rejections"]}};
    const double score = mean_recall(r["classes"]);
    if (score < worst_score) {
      worst_score = score;
      worst = entry;
    }
    worlds.push_back(entry);
    // Pooled boards only merge and report: the world they are given is not used after this.
    if (!families[family]) families[family] = std::make_unique<Scoreboard>(world, per_world);
    families[family]->merge(scores);
    if (!pooled) pooled = std::make_unique<Scoreboard>(world, per_world);
    pooled->merge(scores);
    if (ws == o.score.last) break;
  }
  nlohmann::json report;
  report["truth"] = "generated worlds (world_generator.h): rendered truth boxes, true poses";
  report["scoring_worlds"] = o.score.text();
  report["learning_worlds"] = o.learn ? nlohmann::json(o.learn->text()) : nlohmann::json(nullptr);
  report["knowledge"] = given ? nlohmann::json("given")
                              : nlohmann::json({{"learned_frames_per_world", o.learn_frames},
                                                {"learned_examples", learned_examples}});
  report["frames_per_world"] = o.per_world.frames;
  report["landmark_free_frames_per_world"] = o.per_world.free_frames;
  report["pose_error"] = {{"pitch_deg", o.per_world.pose_error.pitch_deg},
                          {"height_m", o.per_world.pose_error.height_m}};
  report["render_ms_median"] = quantile(render_ms, 0.5);
  nlohmann::json all;
  pooled->report(all);
  report["pooled"] = {
      {"classes", all["classes"]},       {"landmark_free_frames", all["landmark_free_frames"]},
      {"day_frames", all["day_frames"]}, {"night_frames", all["night_frames"]},
      {"stages", all["stages"]},         {"rejections", all["rejections"]}};
  report["summary"] = summary_of(all["classes"]);
  for (auto& [family, board] : families) {
    nlohmann::json fj;
    board->report(fj);
    report["families"][family] = summary_of(fj["classes"]);
  }
  report["worlds"] = worlds;
  report["worst_world"] = worst;
  return report;
}

}  // namespace comap::sim
