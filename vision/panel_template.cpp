#include "vision/panel_template.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "core/rng.hpp"

namespace valvesim {
namespace {

// Fixed seed: the template is part of the panel's geometry, not of an experiment.
constexpr std::uint64_t kTemplateSeed = 0x7a11e5;
constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing functions
constexpr double kSub = 1 << kShift;

const cv::Scalar kPaint(40, 185, 232);  // safety yellow (BGR)
const cv::Scalar kBlack(25, 25, 25);
const cv::Scalar kWhite(235, 235, 235);
const cv::Scalar kBoss(196, 198, 200);  // light machined steel
const cv::Scalar kRed(40, 40, 190);

// Drawing in panel metres on the template image.
struct Canvas {
  cv::Mat img;
  const PanelParams* panel;
  double px_per_m;
  cv::Mat occupied;  // 8U: 255 where an element already is

  cv::Point2d Px(double x_m, double y_m) const {
    return TemplatePixelFromPanelPoint(*panel, img.size(), {x_m, y_m});
  }
  cv::Point Fixed(double x_m, double y_m) const {
    const cv::Point2d p = Px(x_m, y_m);
    return {static_cast<int>(std::lround(p.x * kSub)), static_cast<int>(std::lround(p.y * kSub))};
  }
  int Len(double m) const { return static_cast<int>(std::lround(m * px_per_m * kSub)); }
  int Thick(double m) const { return std::max(1, static_cast<int>(std::lround(m * px_per_m))); }
  cv::Rect Box(double x0, double y0, double x1, double y1) const {
    const cv::Point2d a = Px(x0, y0);
    const cv::Point2d b = Px(x1, y1);
    return cv::Rect(cv::Point(static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))),
                    cv::Point(static_cast<int>(std::ceil(b.x)), static_cast<int>(std::ceil(b.y))));
  }
};

void Rectangle(Canvas& c, double x0, double y0, double x1, double y1, const cv::Scalar& colour,
               double thickness_m) {
  const int t = thickness_m <= 0.0 ? cv::FILLED : c.Thick(thickness_m);
  cv::rectangle(c.img, c.Fixed(x0, y0), c.Fixed(x1, y1), colour, t, cv::LINE_AA, kShift);
}

void Text(Canvas& c, const std::string& text, double x_m, double y_m, double height_m,
          const cv::Scalar& colour, int font = cv::FONT_HERSHEY_DUPLEX) {
  int base = 0;
  const cv::Size s1 = cv::getTextSize(text, font, 1.0, 1, &base);
  const double scale = height_m * c.px_per_m / s1.height;
  const int thick = std::max(1, static_cast<int>(std::lround(scale * 1.6)));
  const cv::Point2d p = c.Px(x_m, y_m);
  cv::putText(c.img, text, cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)), font, scale,
              colour, thick, cv::LINE_AA);
}

/// Width in m of `text` drawn `height_m` tall by Text().
double TextWidth(const std::string& text, double height_m, int font = cv::FONT_HERSHEY_DUPLEX) {
  int base = 0;
  const cv::Size s1 = cv::getTextSize(text, font, 1.0, 1, &base);
  return height_m * s1.width / s1.height;
}

void Grime(Canvas& c, Rng& rng) {
  // Low-frequency blotches (paint wear, marine growth), then a light grain.
  cv::Mat coarse(18, 28, CV_32F);
  for (int r = 0; r < coarse.rows; ++r) {
    for (int k = 0; k < coarse.cols; ++k) coarse.at<float>(r, k) = float(rng.Uniform(-22.0, 22.0));
  }
  cv::Mat field;
  cv::resize(coarse, field, c.img.size(), 0, 0, cv::INTER_CUBIC);
  for (int r = 0; r < c.img.rows; ++r) {
    auto* row = c.img.ptr<cv::Vec3b>(r);
    const float* f = field.ptr<float>(r);
    for (int k = 0; k < c.img.cols; ++k) {
      const double d = f[k] + rng.Uniform(-5.0, 5.0);
      for (int ch = 0; ch < 3; ++ch) row[k][ch] = cv::saturate_cast<uchar>(row[k][ch] + d);
    }
  }
}

void Bolt(Canvas& c, double x, double y, double r, double slot_rad) {
  cv::circle(c.img, c.Fixed(x, y), c.Len(r * 1.35), cv::Scalar(90, 110, 120), cv::FILLED,
             cv::LINE_AA, kShift);
  cv::circle(c.img, c.Fixed(x, y), c.Len(r), cv::Scalar(150, 155, 160), cv::FILLED, cv::LINE_AA,
             kShift);
  const double dx = std::cos(slot_rad) * r * 0.8;
  const double dy = std::sin(slot_rad) * r * 0.8;
  cv::line(c.img, c.Fixed(x - dx, y - dy), c.Fixed(x + dx, y + dy), kBlack, c.Thick(r * 0.35),
           cv::LINE_AA, kShift);
}

void Frame(Canvas& c, Rng& rng) {
  const PanelParams& p = *c.panel;
  const double w = p.width_m / 2;
  const double h = p.height_m / 2;
  const double band = 0.018;
  Rectangle(c, -w, -h, w, h, kBlack, band * 2);
  Rectangle(c, -w + band * 1.6, -h + band * 1.6, w - band * 1.6, h - band * 1.6, kBlack, 0.003);
  const int nx = std::max(2, static_cast<int>(p.width_m / 0.1));
  const int ny = std::max(2, static_cast<int>(p.height_m / 0.1));
  for (int i = 0; i <= nx; ++i) {
    const double x = -w + band * 0.5 + (p.width_m - band) * i / nx;
    Bolt(c, x, -h + band * 0.5, 0.0055, rng.Uniform(0.0, kPi));
    Bolt(c, x, h - band * 0.5, 0.0055, rng.Uniform(0.0, kPi));
  }
  for (int i = 1; i < ny; ++i) {
    const double y = -h + band * 0.5 + (p.height_m - band) * i / ny;
    Bolt(c, -w + band * 0.5, y, 0.0055, rng.Uniform(0.0, kPi));
    Bolt(c, w - band * 0.5, y, 0.0055, rng.Uniform(0.0, kPi));
  }
  const cv::Rect inner = c.Box(-w + band * 2.2, -h + band * 2.2, w - band * 2.2, h - band * 2.2);
  c.occupied.setTo(255);
  c.occupied(inner & cv::Rect(0, 0, c.img.cols, c.img.rows)).setTo(0);
}

void ValveBoss(Canvas& c, int k, double r_boss) {
  const ValveParams& v = c.panel->valves[static_cast<std::size_t>(k)];
  const double x = v.position_P_m.x();
  const double y = v.position_P_m.y();
  cv::circle(c.img, c.Fixed(x, y), c.Len(r_boss + 0.022), kBlack, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(c.img, c.Fixed(x, y), c.Len(r_boss + 0.016), kPaint, cv::FILLED, cv::LINE_AA, kShift);
  for (int i = 0; i < 16; ++i) {
    const double a = i * kPi / 8.0;
    const double r1 = r_boss + 0.002;
    const double r2 = r_boss + ((i % 4 == 0) ? 0.016 : 0.009);
    cv::line(c.img, c.Fixed(x + r1 * std::cos(a), y + r1 * std::sin(a)),
             c.Fixed(x + r2 * std::cos(a), y + r2 * std::sin(a)), kBlack, c.Thick(0.0025),
             cv::LINE_AA, kShift);
  }
  cv::circle(c.img, c.Fixed(x, y), c.Len(r_boss), kBoss, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(c.img, c.Fixed(x, y), c.Len(r_boss), cv::Scalar(110, 110, 110), c.Thick(0.002),
             cv::LINE_AA, kShift);
  const double reach = r_boss + 0.024;
  cv::circle(c.occupied, c.Fixed(x, y), c.Len(reach), cv::Scalar(255), cv::FILLED, cv::LINE_8,
             kShift);
}

// A label next to valve k, on the first side (below, above, left, right) that fits.
void ValveLabel(Canvas& c, int k, double r_boss) {
  const ValveParams& v = c.panel->valves[static_cast<std::size_t>(k)];
  std::string text(1, 'V');  // (not "V" + ...: GCC 12 warns falsely, -Wrestrict)
  text += std::to_string(k + 1);
  const double th = 0.024;
  const double tw = TextWidth(text, th);
  const double off = r_boss + 0.034;
  const std::array<Eigen::Vector2d, 4> corners = {
      Eigen::Vector2d(-tw / 2, off), Eigen::Vector2d(-tw / 2, -off - th),
      Eigen::Vector2d(-off - tw - 0.005, -th / 2), Eigen::Vector2d(off + 0.005, -th / 2)};
  for (const auto& o : corners) {
    const double x0 = v.position_P_m.x() + o.x() - 0.006;
    const double y0 = v.position_P_m.y() + o.y() - 0.006;
    const cv::Rect box = c.Box(x0, y0, x0 + tw + 0.012, y0 + th + 0.012);
    if ((box & cv::Rect(0, 0, c.img.cols, c.img.rows)) != box) continue;
    if (cv::countNonZero(c.occupied(box)) > 0) continue;
    Rectangle(c, x0, y0, x0 + tw + 0.012, y0 + th + 0.012, kBlack, 0);
    Text(c, text, x0 + 0.006, y0 + 0.006 + th, th, kWhite);
    c.occupied(box).setTo(255);
    return;
  }
}

// Tries random free positions for an element of size (w, h) m; returns its top-left or
// false. Deterministic: the positions come from the template's own stream.
bool Place(Canvas& c, Rng& rng, double w, double h, Eigen::Vector2d* top_left) {
  const PanelParams& p = *c.panel;
  const double margin = 0.008;
  for (int attempt = 0; attempt < 400; ++attempt) {
    const double x0 = rng.Uniform(-p.width_m / 2, p.width_m / 2 - w);
    const double y0 = rng.Uniform(-p.height_m / 2, p.height_m / 2 - h);
    const cv::Rect box = c.Box(x0 - margin, y0 - margin, x0 + w + margin, y0 + h + margin);
    if ((box & cv::Rect(0, 0, c.img.cols, c.img.rows)) != box) continue;
    if (cv::countNonZero(c.occupied(box)) > 0) continue;
    c.occupied(box).setTo(255);
    *top_left = {x0, y0};
    return true;
  }
  return false;
}

void CodeBlock(Canvas& c, Rng& rng, const Eigen::Vector2d& tl, double cell) {
  // 6 x 6 cells: a black border around a random 4 x 4 code, on a white quiet zone.
  Rectangle(c, tl.x(), tl.y(), tl.x() + 7 * cell, tl.y() + 7 * cell, kWhite, 0);
  const double x0 = tl.x() + cell / 2;
  const double y0 = tl.y() + cell / 2;
  Rectangle(c, x0, y0, x0 + 6 * cell, y0 + 6 * cell, kBlack, 0);
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) {
      if (rng.Uniform() < 0.5) continue;
      const double x = x0 + (k + 1) * cell;
      const double y = y0 + (r + 1) * cell;
      Rectangle(c, x, y, x + cell, y + cell, kWhite, 0);
    }
  }
}

void Gauge(Canvas& c, Rng& rng, const Eigen::Vector2d& tl, double d) {
  const double r = d / 2;
  const double x = tl.x() + r;
  const double y = tl.y() + r;
  cv::circle(c.img, c.Fixed(x, y), c.Len(r), kBlack, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(c.img, c.Fixed(x, y), c.Len(r * 0.86), kWhite, cv::FILLED, cv::LINE_AA, kShift);
  for (int i = 0; i <= 10; ++i) {
    const double a = DegToRad(135.0 + 27.0 * i);
    const double r1 = r * (i % 5 == 0 ? 0.55 : 0.68);
    cv::line(c.img, c.Fixed(x + r1 * std::cos(a), y + r1 * std::sin(a)),
             c.Fixed(x + r * 0.8 * std::cos(a), y + r * 0.8 * std::sin(a)), kBlack,
             c.Thick(r * 0.06), cv::LINE_AA, kShift);
  }
  const double a = DegToRad(rng.Uniform(150.0, 390.0));
  cv::line(c.img, c.Fixed(x, y), c.Fixed(x + r * 0.7 * std::cos(a), y + r * 0.7 * std::sin(a)),
           kRed, c.Thick(r * 0.08), cv::LINE_AA, kShift);
  cv::circle(c.img, c.Fixed(x, y), c.Len(r * 0.1), kBlack, cv::FILLED, cv::LINE_AA, kShift);
}

void Warning(Canvas& c, const Eigen::Vector2d& tl, double s) {
  const std::array<cv::Point, 3> tri = {c.Fixed(tl.x() + s / 2, tl.y()),
                                        c.Fixed(tl.x() + s, tl.y() + s * 0.87),
                                        c.Fixed(tl.x(), tl.y() + s * 0.87)};
  cv::fillConvexPoly(c.img, tri.data(), 3, kBlack, cv::LINE_AA, kShift);
  const double i = s * 0.16;
  const std::array<cv::Point, 3> in = {c.Fixed(tl.x() + s / 2, tl.y() + i * 1.3),
                                       c.Fixed(tl.x() + s - i, tl.y() + s * 0.87 - i * 0.55),
                                       c.Fixed(tl.x() + i, tl.y() + s * 0.87 - i * 0.55)};
  cv::fillConvexPoly(c.img, in.data(), 3, kPaint, cv::LINE_AA, kShift);
  Text(c, "!", tl.x() + s * 0.43, tl.y() + s * 0.76, s * 0.42, kBlack);
}

void Markings(Canvas& c, Rng& rng) {
  const double s = std::min(c.panel->width_m / 0.8, c.panel->height_m / 0.5);
  Eigen::Vector2d tl;
  const std::string title = "VALVE PANEL P-01";
  const double th = 0.022 * s;
  const double tw = TextWidth(title, th);
  if (Place(c, rng, tw + 0.02, th + 0.02, &tl)) {
    Rectangle(c, tl.x(), tl.y(), tl.x() + tw + 0.02, tl.y() + th + 0.02, kBlack, 0);
    Text(c, title, tl.x() + 0.01, tl.y() + 0.01 + th, th, kWhite);
  }
  const double cell = 0.012 * s;
  for (int i = 0; i < 10; ++i) {
    if (Place(c, rng, 7 * cell, 7 * cell, &tl)) CodeBlock(c, rng, tl, cell);
  }
  for (int i = 0; i < 2; ++i) {
    if (Place(c, rng, 0.07 * s, 0.07 * s, &tl)) Gauge(c, rng, tl, 0.07 * s);
  }
  for (int i = 0; i < 3; ++i) {
    if (Place(c, rng, 0.05 * s, 0.045 * s, &tl)) Warning(c, tl, 0.05 * s);
  }
  const std::array<const char*, 8> labels = {"ROV ONLY", "ISO 13628-8", "MAX 30 Nm", "HP-2",
                                             "ISOLATE",  "CLASS 4",     "NO 7",      "LP-B"};
  for (const char* label : labels) {
    const double h = rng.Uniform(0.012, 0.02) * s;
    const double w = TextWidth(label, h, cv::FONT_HERSHEY_SIMPLEX);
    if (!Place(c, rng, w + 0.008, h + 0.008, &tl)) continue;
    Rectangle(c, tl.x(), tl.y(), tl.x() + w + 0.008, tl.y() + h + 0.008, kWhite, 0);
    Text(c, label, tl.x() + 0.004, tl.y() + 0.004 + h, h, kBlack, cv::FONT_HERSHEY_SIMPLEX);
  }
}

}  // namespace

double ValveBossRadius_m(const PanelParams& panel) {
  // As large as the T-bar needs (its half length plus room for an oblique view), but never
  // touching a neighbour's boss and its tick ring.
  double r = 0.62 * panel.crossbar_length_m;
  for (std::size_t i = 0; i < panel.valves.size(); ++i) {
    for (std::size_t j = i + 1; j < panel.valves.size(); ++j) {
      const double d = (panel.valves[i].position_P_m - panel.valves[j].position_P_m).norm();
      r = std::min(r, d / 2 - 0.03);
    }
  }
  return std::max(r, 0.55 * panel.crossbar_length_m);
}

Eigen::Vector2d FacePointFromTemplatePixel(const Eigen::Vector2d& face_size_m, const cv::Size& size,
                                           const cv::Point2d& uv) {
  const double w = face_size_m.x(), h = face_size_m.y();
  return {(uv.x + 0.5) * w / size.width - w / 2, (uv.y + 0.5) * h / size.height - h / 2};
}

cv::Point2d TemplatePixelFromFacePoint(const Eigen::Vector2d& face_size_m, const cv::Size& size,
                                       const Eigen::Vector2d& xy_P_m) {
  const double w = face_size_m.x(), h = face_size_m.y();
  return {(xy_P_m.x() + w / 2) * size.width / w - 0.5,
          (xy_P_m.y() + h / 2) * size.height / h - 0.5};
}

Eigen::Vector2d PanelPointFromTemplatePixel(const PanelParams& panel, const cv::Size& size,
                                            const cv::Point2d& uv) {
  return FacePointFromTemplatePixel({panel.width_m, panel.height_m}, size, uv);
}

cv::Point2d TemplatePixelFromPanelPoint(const PanelParams& panel, const cv::Size& size,
                                        const Eigen::Vector2d& xy_P_m) {
  return TemplatePixelFromFacePoint({panel.width_m, panel.height_m}, size, xy_P_m);
}

cv::Mat GeneratePanelTemplate(const PanelParams& panel, int width_px) {
  if (width_px < 64) {
    throw std::invalid_argument("panel template width must be >= 64 px, got " +
                                std::to_string(width_px));
  }
  const int height_px =
      std::max(16, static_cast<int>(std::lround(width_px * panel.height_m / panel.width_m)));
  Canvas c{cv::Mat(height_px, width_px, CV_8UC3, kPaint), &panel, width_px / panel.width_m,
           cv::Mat(height_px, width_px, CV_8U, cv::Scalar(0))};
  Rng rng(kTemplateSeed, "panel_template");
  Grime(c, rng);
  Frame(c, rng);
  const double r_boss = ValveBossRadius_m(panel);
  for (int k = 0; k < static_cast<int>(panel.valves.size()); ++k) ValveBoss(c, k, r_boss);
  for (int k = 0; k < static_cast<int>(panel.valves.size()); ++k) ValveLabel(c, k, r_boss);
  Markings(c, rng);
  return c.img;
}

}  // namespace valvesim
