#include <cairo.h>

#include <memory>

#include "host/common/error.h"
#include "host/render/outputs.h"
#include "host/render/painter.h"

namespace sigcl::render {
namespace {

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string sheet_png(const Scene& s) {
  const int cells = kSheetColumns * kSheetRows;
  const Canvas canvas(CAIRO_FORMAT_RGB24, kSheetColumns * kSheetCellWidth,
                      kSheetRows * kSheetCellHeight);
  cairo_t* cr = canvas.cr();
  const Framing framing = fit_framing(s);
  for (int i = 0; i < cells; ++i) {
    // Evenly spaced, first and last frame included.
    const int t = cells == 1 || s.frames == 1
                      ? 0
                      : static_cast<int>(static_cast<long long>(i) * (s.frames - 1) / (cells - 1));
    cairo_save(cr);
    cairo_translate(cr, (i % kSheetColumns) * kSheetCellWidth,
                    (i / kSheetColumns) * kSheetCellHeight);
    paint_frame(cr, s, framing, t, kSheetCellWidth, kSheetCellHeight);
    cairo_rectangle(cr, 0.5, 0.5, kSheetCellWidth - 1, kSheetCellHeight - 1);
    cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  std::string png;
  if (cairo_surface_write_to_png_stream(canvas.surface(), append_png, &png) != CAIRO_STATUS_SUCCESS)
    throw RuntimeError("cairo: cannot encode the contact sheet as PNG");
  return png;
}

}  // namespace sigcl::render
