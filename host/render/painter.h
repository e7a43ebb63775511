#pragma once
// Drawing one frame of a scene with cairo: the skeleton from the front and from the side,
// bones coloured by body side, the active JMI joints of a running gesture highlighted.
#include <cairo.h>

#include <array>
#include <memory>

#include "host/render/scene.h"

namespace sigcl::render {

// A fixed camera per view, fitted once to the whole motion so the body does not jump.
struct Framing {
  double centre_x = 0, centre_y = 0, centre_z = 0;  // of the motion's bounding box
  double extent = 1;                                // metres the panel's height spans
  double floor_y = 0;                               // lowest joint over the motion
};
Framing fit_framing(const Scene& scene);

enum class View { front, side };

// Draws frame `t` into the rectangle (x, y, w, h) of `cr`, one view. With `caption` the view's
// name, the time and the running gestures are written on it.
void paint_view(cairo_t* cr, const Scene& scene, const Framing& framing, int t, View view, double x,
                double y, double w, double h, bool caption);

// An image surface with its drawing context; RuntimeError when cairo cannot make one.
class Canvas {
 public:
  Canvas(cairo_format_t format, int width, int height);
  cairo_surface_t* surface() const { return surface_.get(); }
  cairo_t* cr() const { return cr_.get(); }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_;
};

// Front and side side by side across the whole surface.
void paint_frame(cairo_t* cr, const Scene& scene, const Framing& framing, int t, double w,
                 double h);

}  // namespace sigcl::render
