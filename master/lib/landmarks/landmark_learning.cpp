#include "landmarks/landmark_learning.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "geometry/angles.h"

namespace comap::master::landmarks {

namespace {

using geometry::kPi;

using ExampleList = std::vector<const LabelledExample*>;

std::map<std::string, ExampleList> group_by_class(const std::vector<LabelledExample>& examples) {
  std::map<std::string, ExampleList> by_class;
  for (const auto& e : examples) {
    if (e.landmark_class.empty()) throw std::invalid_argument("learning: an example without class");
    if (!(e.size.minCoeff() > 0)) throw std::invalid_argument("learning: an example without size");
    by_class[e.landmark_class].push_back(&e);
  }
  return by_class;
}

// Size range and mean, bottom-height range and minimum fill.
void learn_geometry(const ExampleList& list, const LearningOptions& o, ClassModel& m) {
  Eigen::Vector2d lo = list.front()->size, hi = lo, sum = Eigen::Vector2d::Zero();
  double bmin = 1e9, bmax = -1e9;
  std::vector<double> fills;
  for (const auto* e : list) {
    lo = lo.cwiseMin(e->size);
    hi = hi.cwiseMax(e->size);
    sum += e->size;
    if (std::isfinite(e->bottom_height)) {
      bmin = std::min(bmin, e->bottom_height);
      bmax = std::max(bmax, e->bottom_height);
    }
    if (std::isfinite(e->fill)) fills.push_back(e->fill);
  }
  m.size_mean = sum / static_cast<double>(list.size());
  m.size_min = lo * (1.0 - o.size_margin);
  m.size_max = hi * (1.0 + o.size_margin);
  if (bmin <= bmax) {
    m.bottom_min = bmin - o.bottom_margin;
    m.bottom_max = bmax + o.bottom_margin;
  } else {
    m.bottom_min = -10.0;
    m.bottom_max = 10.0;
  }
  // Fill: a low percentile of the fills seen (a few badly segmented examples aside).
  if (!fills.empty()) {
    std::sort(fills.begin(), fills.end());
    const double low = fills[static_cast<std::size_t>(o.fill_quantile * (fills.size() - 1))];
    m.min_fill = std::clamp(low - o.fill_margin, 0.5, 0.9);
  } else {
    m.min_fill = o.default_min_fill;
  }
}

// A handle when most examples have one (its mean position).
// Height and inset offsets from the mean handle that the search window still covers (metres).
constexpr double kHandlePlaceHeight = 0.05, kHandlePlaceInset = 0.08;

void learn_handle(const ExampleList& list, ClassModel& m) {
  int with_handle = 0;
  Eigen::Vector2d handle_sum = Eigen::Vector2d::Zero();
  for (const auto* e : list)
    if (e->handle) {
      ++with_handle;
      handle_sum += *e->handle;
    }
  if (with_handle * 5 < static_cast<int>(list.size()) * 4) return;
  const Eigen::Vector2d mean = handle_sum / with_handle;
  // The handle is looked for in one place (handle_evidence.h): only when 4 in 5 of the
  // handles sit there (within the search window's half size) is it part of the model. Across
  // buildings handles vary (levers, knobs, bars, heights, double doors): no handle model.
  int in_place = 0;
  for (const auto* e : list)
    if (e->handle && std::abs(e->handle->x() - mean.x()) <= kHandlePlaceHeight &&
        std::abs(e->handle->y() - mean.y()) <= kHandlePlaceInset)
      ++in_place;
  if (in_place * 5 < with_handle * 4) return;
  m.handle = true;
  m.handle_height = mean.x();
  m.handle_inset = mean.y();
}

struct ColourCluster {
  bool achromatic;
  double ca = 0, cb = 0;  // sum of the members' unit hue vectors
  std::vector<cv::Vec3f> members;
  double hue() const {
    const double h = std::atan2(cb, ca) * 180.0 / kPi;
    return h < 0 ? h + 360.0 : h;
  }
};

// Each observed colour joins the first cluster of its kind (achromatic or not) it is close
// to in hue and mean saturation, or starts one.
std::vector<ColourCluster> cluster_colours(const ExampleList& list, const LearningOptions& o) {
  std::vector<ColourCluster> clusters;
  for (const auto* e : list) {
    if (!e->observed_hsv) continue;
    const cv::Vec3f c = *e->observed_hsv;
    const bool achro = c[1] < o.achromatic_saturation;
    ColourCluster* into = nullptr;
    for (auto& cl : clusters) {
      if (cl.achromatic != achro) continue;
      double s_mean = 0;
      for (const auto& mc : cl.members) s_mean += mc[1];
      s_mean /= static_cast<double>(cl.members.size());
      if (achro || (hue_difference(cl.hue(), c[0]) <= o.hue_cluster_deg &&
                    std::abs(s_mean - c[1]) <= o.saturation_cluster)) {
        into = &cl;
        break;
      }
    }
    if (!into) {
      clusters.push_back(ColourCluster{achro, 0, 0, {}});
      into = &clusters.back();
    }
    into->ca += std::cos(c[0] * kPi / 180.0);
    into->cb += std::sin(c[0] * kPi / 180.0);
    into->members.push_back(c);
  }
  return clusters;
}

ColourPrototype prototype(const ColourCluster& cl, const LearningOptions& o) {
  ColourPrototype p;
  p.achromatic = cl.achromatic;
  p.count = static_cast<int>(cl.members.size());
  const double h = cl.hue();
  double dh = 0, smin = 255, smax = 0, vmin = 255, ss = 0, vs = 0;
  for (const auto& c : cl.members) {
    dh = std::max(dh, hue_difference(h, c[0]));
    smin = std::min<double>(smin, c[1]);
    smax = std::max<double>(smax, c[1]);
    vmin = std::min<double>(vmin, c[2]);
    ss += c[1];
    vs += c[2];
  }
  p.hsv = cv::Vec3f(static_cast<float>(cl.achromatic ? 0.0 : h), static_cast<float>(ss / p.count),
                    static_cast<float>(vs / p.count));
  p.hue_tolerance = static_cast<float>(std::max<double>(o.min_hue_tolerance, dh + 5.0));
  p.s_min = static_cast<float>(std::max(0.0, smin - o.saturation_margin));
  p.s_max = static_cast<float>(std::min(255.0, smax + o.saturation_margin));
  if (p.achromatic) p.s_max = std::min(p.s_max, o.achromatic_saturation + o.saturation_margin);
  p.v_min = static_cast<float>(vmin * o.value_floor);
  p.v_max = 255.0f;
  return p;
}

}  // namespace

std::vector<ColourPrototype> learn_colours(const ExampleList& examples, const LearningOptions& o) {
  std::vector<ColourPrototype> colours;
  for (const auto& cl : cluster_colours(examples, o)) colours.push_back(prototype(cl, o));
  return colours;
}

LandmarkKnowledge learn_from_examples(const std::vector<LabelledExample>& examples,
                                      const LearningOptions& o) {
  LandmarkKnowledge k;
  for (const auto& [name, list] : group_by_class(examples)) {
    ClassModel m;
    m.name = name;
    m.shape = list.front()->shape;
    m.examples = static_cast<int>(list.size());
    learn_geometry(list, o, m);
    learn_handle(list, m);
    m.colours = learn_colours(list, o);
    if (o.max_colour_prototypes > 0 &&
        static_cast<int>(m.colours.size()) > o.max_colour_prototypes) {
      m.colours.clear();
      m.any_colour = true;
    }
    k.classes.push_back(m);
  }
  return k;
}

std::optional<LabelledExample> observe_example(const Segmentation& seg, const cv::Rect& box,
                                               const LabelledExample& label, double min_iou) {
  const Region* best = nullptr;
  double best_iou = 0;
  for (const Region& r : seg.regions) {
    const double inter = (r.box & box).area();
    if (inter <= 0) continue;
    const double iou = inter / (r.box.area() + box.area() - inter);
    if (iou > best_iou) {
      best_iou = iou;
      best = &r;
    }
  }
  if (!best || best_iou < min_iou) return std::nullopt;
  LabelledExample e = label;
  e.observed_hsv = best->mean_hsv;
  e.fill = best->fill;
  return e;
}

}  // namespace comap::master::landmarks
