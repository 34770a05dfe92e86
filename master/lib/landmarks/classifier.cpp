#include "landmarks/classifier.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "config/yaml_fields.h"

namespace comap::master::landmarks {

namespace {

constexpr double kPi = 3.14159265358979323846;

double hue_difference(double a, double b) {
  double d = std::abs(a - b);
  while (d > 360.0) d -= 360.0;
  return d > 180.0 ? 360.0 - d : d;
}

cv::Vec3f rgb_to_hsv(const std::array<int, 3>& rgb) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(rgb[2], rgb[1], rgb[0]));
  cv::Mat hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
  return {h[0] * 2.0f, static_cast<float>(h[1]), static_cast<float>(h[2])};
}

Shape parse_shape(config::Fields& f, const char* key) {
  const YAML::Node n = f.node(key);
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "rectangle") return Shape::rectangle;
  if (s == "cylinder") return Shape::cylinder;
  f.fail(n, std::string("key '") + key + "' must be 'rectangle' or 'cylinder'");
}

}  // namespace

const char* to_string(Shape shape) { return shape == Shape::rectangle ? "rectangle" : "cylinder"; }

bool ColourPrototype::matches(const cv::Vec3f& c) const {
  if (c[1] < s_min || c[1] > s_max || c[2] < v_min || c[2] > v_max) return false;
  if (achromatic) return true;
  return hue_difference(c[0], hsv[0]) <= hue_tolerance;
}

const ColourPrototype* ClassModel::colour_match(const cv::Vec3f& c) const {
  const ColourPrototype* best = nullptr;
  double best_d = 0;
  for (const auto& p : colours) {
    if (!p.matches(c)) continue;
    const double d = p.achromatic ? std::abs(c[2] - p.hsv[2]) : hue_difference(c[0], p.hsv[0]);
    if (!best || d < best_d) {
      best = &p;
      best_d = d;
    }
  }
  return best;
}

const ClassModel* LandmarkKnowledge::find(const std::string& name) const {
  for (const auto& c : classes)
    if (c.name == name) return &c;
  return nullptr;
}

LandmarkKnowledge learn_from_examples(const std::vector<LabelledExample>& examples,
                                      const LearningOptions& o) {
  std::map<std::string, std::vector<const LabelledExample*>> by_class;
  for (const auto& e : examples) {
    if (e.landmark_class.empty()) throw std::invalid_argument("learning: an example without class");
    if (!(e.size.minCoeff() > 0)) throw std::invalid_argument("learning: an example without size");
    by_class[e.landmark_class].push_back(&e);
  }
  LandmarkKnowledge k;
  for (const auto& [name, list] : by_class) {
    ClassModel m;
    m.name = name;
    m.shape = list.front()->shape;
    m.examples = static_cast<int>(list.size());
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
    // A handle when most examples have one (its mean position).
    int with_handle = 0;
    Eigen::Vector2d handle_sum = Eigen::Vector2d::Zero();
    for (const auto* e : list)
      if (e->handle) {
        ++with_handle;
        handle_sum += *e->handle;
      }
    if (with_handle * 5 >= static_cast<int>(list.size()) * 4) {
      m.handle = true;
      m.handle_height = handle_sum.x() / with_handle;
      m.handle_inset = handle_sum.y() / with_handle;
    }

    // Colour prototypes: achromatic examples share one, chromatic ones cluster by hue.
    struct Cluster {
      bool achromatic;
      double ca = 0, cb = 0;
      std::vector<cv::Vec3f> members;
      double hue() const {
        const double h = std::atan2(cb, ca) * 180.0 / kPi;
        return h < 0 ? h + 360.0 : h;
      }
    };
    std::vector<Cluster> clusters;
    for (const auto* e : list) {
      if (!e->observed_hsv) continue;
      const cv::Vec3f c = *e->observed_hsv;
      const bool achro = c[1] < o.achromatic_saturation;
      Cluster* into = nullptr;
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
        clusters.push_back(Cluster{achro, 0, 0, {}});
        into = &clusters.back();
      }
      into->ca += std::cos(c[0] * kPi / 180.0);
      into->cb += std::sin(c[0] * kPi / 180.0);
      into->members.push_back(c);
    }
    for (const auto& cl : clusters) {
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
      p.hsv = cv::Vec3f(static_cast<float>(cl.achromatic ? 0.0 : h),
                        static_cast<float>(ss / p.count), static_cast<float>(vs / p.count));
      p.hue_tolerance = static_cast<float>(std::max<double>(o.min_hue_tolerance, dh + 5.0));
      p.s_min = static_cast<float>(std::max(0.0, smin - o.saturation_margin));
      p.s_max = static_cast<float>(std::min(255.0, smax + o.saturation_margin));
      if (p.achromatic) p.s_max = std::min(p.s_max, o.achromatic_saturation + o.saturation_margin);
      p.v_min = static_cast<float>(vmin * o.value_floor);
      p.v_max = 255.0f;
      m.colours.push_back(p);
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

std::vector<LabelledExample> parse_measured_objects(const std::string& yaml_text,
                                                    const std::string& source) {
  const YAML::Node root = config::parse_yaml(yaml_text, source);
  config::Fields top(root, source, "measured objects");
  const YAML::Node list = top.node("objects");
  top.finish();
  std::vector<LabelledExample> out;
  for (const YAML::Node& item : config::sequence(list, source, "objects")) {
    config::Fields f(item, source, "object");
    LabelledExample e;
    e.landmark_class = f.text("class");
    e.shape = parse_shape(f, "shape");
    e.size = {f.positive("width"), f.positive("height")};
    e.bottom_height = f.number("bottom");
    const auto rgb = f.numbers("colour_rgb", 3);
    std::array<int, 3> c{};
    for (int i = 0; i < 3; ++i) {
      if (rgb[i] < 0 || rgb[i] > 255) f.fail(f.self()["colour_rgb"], "colour_rgb must be 0..255");
      c[i] = static_cast<int>(std::lround(rgb[i]));
    }
    e.observed_hsv = rgb_to_hsv(c);
    if (f.has("handle")) {
      const auto h = f.numbers("handle", 2);
      e.handle = Eigen::Vector2d(h[0], h[1]);
    }
    f.finish();
    out.push_back(e);
  }
  return out;
}

std::vector<LabelledExample> load_measured_objects(const std::string& path) {
  return parse_measured_objects(config::read_text_file(path), path);
}

std::string knowledge_to_yaml(const LandmarkKnowledge& k) {
  YAML::Emitter y;
  y.SetDoublePrecision(5);
  y << YAML::Comment("comap landmark knowledge: per-class size and colour models from learning");
  y << YAML::BeginMap;
  y << YAML::Key << "min_visibility" << YAML::Value << k.min_visibility;
  y << YAML::Key << "classes" << YAML::Value << YAML::BeginSeq;
  auto pair = [&](double a, double b) {
    y << YAML::Flow << YAML::BeginSeq << a << b << YAML::EndSeq;
  };
  for (const ClassModel& m : k.classes) {
    y << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << m.name;
    y << YAML::Key << "shape" << YAML::Value << to_string(m.shape);
    y << YAML::Key << "examples" << YAML::Value << m.examples;
    y << YAML::Key << "size_mean" << YAML::Value;
    pair(m.size_mean.x(), m.size_mean.y());
    y << YAML::Key << "size_min" << YAML::Value;
    pair(m.size_min.x(), m.size_min.y());
    y << YAML::Key << "size_max" << YAML::Value;
    pair(m.size_max.x(), m.size_max.y());
    y << YAML::Key << "bottom_height" << YAML::Value;
    pair(m.bottom_min, m.bottom_max);
    y << YAML::Key << "min_fill" << YAML::Value << m.min_fill;
    y << YAML::Key << "handle" << YAML::Value;
    if (m.handle)
      pair(m.handle_height, m.handle_inset);
    else
      y << YAML::Null;
    y << YAML::Key << "colours" << YAML::Value << YAML::BeginSeq;
    for (const ColourPrototype& p : m.colours) {
      y << YAML::Flow << YAML::BeginMap;
      y << YAML::Key << "hsv" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.hsv[0] << p.hsv[1]
        << p.hsv[2] << YAML::EndSeq;
      y << YAML::Key << "achromatic" << YAML::Value << p.achromatic;
      y << YAML::Key << "hue_tolerance" << YAML::Value << p.hue_tolerance;
      y << YAML::Key << "saturation" << YAML::Value;
      pair(p.s_min, p.s_max);
      y << YAML::Key << "value" << YAML::Value;
      pair(p.v_min, p.v_max);
      y << YAML::Key << "count" << YAML::Value << p.count;
      y << YAML::EndMap;
    }
    y << YAML::EndSeq;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

LandmarkKnowledge parse_knowledge(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = config::parse_yaml(yaml_text, source);
  config::Fields top(root, source, "landmark knowledge");
  LandmarkKnowledge k;
  k.min_visibility = top.number("min_visibility");
  if (k.min_visibility < 0 || k.min_visibility > 1)
    top.fail(root["min_visibility"], "min_visibility must be in 0..1");
  const YAML::Node classes = top.node("classes");
  top.finish();
  for (const YAML::Node& item : config::sequence(classes, source, "classes")) {
    config::Fields f(item, source, "class");
    ClassModel m;
    m.name = f.text("name");
    if (k.find(m.name)) f.fail(item["name"], "class '" + m.name + "' appears twice");
    m.shape = parse_shape(f, "shape");
    m.examples = f.integer("examples", 0);
    m.size_mean = f.vec2("size_mean");
    m.size_min = f.vec2("size_min");
    m.size_max = f.vec2("size_max");
    if (!(m.size_min.minCoeff() > 0) || (m.size_max - m.size_min).minCoeff() < 0)
      f.fail(item["size_max"], "sizes must be > 0 with size_min <= size_max");
    const Eigen::Vector2d b = f.vec2("bottom_height");
    m.bottom_min = b.x();
    m.bottom_max = b.y();
    m.min_fill = f.number("min_fill");
    {
      const YAML::Node h = f.node("handle");
      if (!h.IsNull()) {
        const Eigen::Vector2d hv = f.vec2("handle");
        m.handle = true;
        m.handle_height = hv.x();
        m.handle_inset = hv.y();
      }
    }
    const YAML::Node colours = f.node("colours");
    f.finish();
    for (const YAML::Node& c : config::sequence(colours, source, "colours")) {
      config::Fields g(c, source, "colour");
      ColourPrototype p;
      const Eigen::Vector3d hsv = g.vec3("hsv");
      p.hsv = cv::Vec3f(static_cast<float>(hsv.x()), static_cast<float>(hsv.y()),
                        static_cast<float>(hsv.z()));
      p.achromatic = g.boolean("achromatic");
      p.hue_tolerance = static_cast<float>(g.positive("hue_tolerance"));
      const Eigen::Vector2d s = g.vec2("saturation"), v = g.vec2("value");
      p.s_min = static_cast<float>(s.x());
      p.s_max = static_cast<float>(s.y());
      p.v_min = static_cast<float>(v.x());
      p.v_max = static_cast<float>(v.y());
      p.count = g.integer("count", 0);
      g.finish();
      m.colours.push_back(p);
    }
    k.classes.push_back(m);
  }
  return k;
}

LandmarkKnowledge load_knowledge(const std::string& path) {
  return parse_knowledge(config::read_text_file(path), path);
}

void save_knowledge(const LandmarkKnowledge& knowledge, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot write the knowledge file");
  out << knowledge_to_yaml(knowledge);
  if (!out) throw std::runtime_error(path + ": write failed");
}

bool plausible_region(const Region& r, const LandmarkKnowledge& k) {
  // Too few pixels to measure (an extinguisher beyond about 9 m): not a feature yet.
  if (r.box.height < 30 || r.box.width < 6 || r.area < 150) return false;
  for (const ClassModel& m : k.classes)
    if (r.fill >= m.min_fill - 0.1 && m.colour_match(r.mean_hsv)) return true;
  return false;
}

void measure(const camera::StereoCamera& cam, const Eigen::Isometry3d& T, Candidate& c) {
  // Planar: every corner on the disparity plane.
  Measurement& p = c.planar;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f& q = c.quad_px[i];
    p.corners_camera[i] = cam.point(q.x, q.y, c.face_plane().at(q.x, q.y));
  }
  // Upright: the vertical plane through the centre, square to the horizontal line of sight.
  Measurement& u = c.upright;
  {
    const double uc = 0.25 * (c.quad_px[0].x + c.quad_px[1].x + c.quad_px[2].x + c.quad_px[3].x);
    const double vc = 0.25 * (c.quad_px[0].y + c.quad_px[1].y + c.quad_px[2].y + c.quad_px[3].y);
    const Eigen::Vector3d centre = cam.point(uc, vc, c.stereo.plane.at(uc, vc));
    const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
    Eigen::Vector3d n = -(centre - centre.dot(up) * up);
    n = n.norm() > 1e-9 ? Eigen::Vector3d(n.normalized())
                        : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    for (int i = 0; i < 4; ++i) {
      const cv::Point2f& q = c.quad_px[i];
      const Eigen::Vector3d ray((q.x - cam.cx) / cam.fx, (q.y - cam.cy) / cam.fy, 1.0);
      const double den = n.dot(ray);
      u.corners_camera[i] =
          std::abs(den) > 1e-9 ? Eigen::Vector3d(ray * (n.dot(centre) / den)) : centre;
    }
    u.normal_camera = n;
  }
  for (Measurement* m : {&p, &u}) {
    const auto& k = m->corners_camera;
    m->size = {0.5 * ((k[1] - k[0]).norm() + (k[2] - k[3]).norm()),
               0.5 * ((k[3] - k[0]).norm() + (k[2] - k[1]).norm())};
    m->centre_camera = 0.25 * (k[0] + k[1] + k[2] + k[3]);
    m->bottom_height = 0.5 * ((T * k[2]).z() + (T * k[3]).z());
    m->top_height = 0.5 * ((T * k[0]).z() + (T * k[1]).z());
  }
  Eigen::Vector3d n =
      (p.corners_camera[1] - p.corners_camera[0]).cross(p.corners_camera[3] - p.corners_camera[0]);
  if (n.norm() > 1e-9) n.normalize();
  if (n.dot(p.centre_camera) > 0) n = -n;
  p.normal_camera = n;
  for (Measurement* m : {&p, &u})
    m->view_angle =
        std::acos(std::clamp(-m->normal_camera.dot(m->centre_camera.normalized()), -1.0, 1.0));
}

Classification classify(const Candidate& c, const LandmarkKnowledge& k,
                        const ClassifierOptions& o) {
  Classification best;
  best.reason = "no class";
  std::string reason;
  for (const ClassModel& m : k.classes) {
    auto reject = [&](const std::string& why) {
      reason += (reason.empty() ? "" : "; ") + m.name + ": " + why;
    };
    const Measurement& g = c.measurement(m.shape);
    const ColourPrototype* colour = m.colour_match(c.mean_hsv);
    if (!colour) {
      reject("colour");
      continue;
    }
    if (c.fill < m.min_fill) {
      reject("fill");
      continue;
    }
    if (!c.stereo.ok || c.stereo.match_score < o.min_match_score) {
      reject("stereo");
      continue;
    }
    if (c.stereo.rms > o.max_plane_rms) {
      reject("plane rms");
      continue;
    }
    if (m.shape == Shape::rectangle) {
      // Enough of the outline: at most two sides unseen, and a face cut at top and bottom
      // must show both vertical sides.
      const bool lu = c.clipped_left || c.occluded_left, ru = c.clipped_right || c.occluded_right;
      const int unseen = lu + ru + c.top_unseen() + c.bottom_unseen();
      if (unseen >= 3 || (c.top_unseen() && c.bottom_unseen() && (lu || ru))) {
        reject("outline unseen");
        continue;
      }
      // The bottom is left out: furniture in front often notches it.
      const bool seen[3] = {!lu, !ru, !c.top_unseen()};
      double off = 0.0;
      for (int s = 0; s < 3; ++s)
        if (seen[s]) off = std::max(off, c.outline_off[s]);
      if (off > o.max_outline_off) {
        reject("not a rectangle");
        continue;
      }
      if (std::abs(std::asin(std::clamp(g.normal_world_z, -1.0, 1.0))) > o.max_tilt) {
        reject("not upright");
        continue;
      }
    }
    if (m.shape == Shape::rectangle && g.view_angle > o.max_view_angle) {
      reject("view angle");
      continue;
    }
    // Metric size: never larger than the class, and seen at least min_visibility of it.
    if (g.size.x() > m.size_max.x() || g.size.y() > m.size_max.y()) {
      reject("too large");
      continue;
    }
    const double vis_w = std::min(1.0, g.size.x() / m.size_min.x());
    const double vis_h = std::min(1.0, g.size.y() / m.size_min.y());
    const double vis_left = vis_w * vis_h;
    const double vis_right = vis_left * c.stereo.right_inside;
    if (vis_left < k.min_visibility || vis_right < k.min_visibility) {
      reject("visibility");
      continue;
    }
    // Where it stands: the bottom edge (or the top edge less the height) above the floor.
    double bottom = g.bottom_height;
    if (c.bottom_unseen()) bottom = g.top_height - m.size_mean.y();
    const double slack = c.bottom_unseen() ? (m.size_max.y() - m.size_min.y()) / 2 + 0.05 : 0.0;
    if (c.bottom_unseen() && c.top_unseen()) {
      // Neither edge seen: only the size says what it is (already checked).
    } else if (bottom < m.bottom_min - slack || bottom > m.bottom_max + slack) {
      reject("bottom height");
      continue;
    }
    const double size_dev = (g.size - m.size_mean).cwiseQuotient(m.size_mean).norm();
    const double score = std::clamp(1.0 - size_dev, 0.0, 1.0) * c.stereo.match_score;
    if (score > best.score || best.landmark_class.empty()) {
      best.landmark_class = m.name;
      best.score = score;
      best.visibility_left = vis_left;
      best.visibility_right = vis_right;
      best.reason = "ok";
    }
  }
  if (best.landmark_class.empty()) best.reason = reason.empty() ? "no class" : reason;
  return best;
}

}  // namespace comap::master::landmarks
