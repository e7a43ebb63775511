#include "host/ops/row_layout.h"

#include <string>

#include "host/ops/launch.h"

namespace sigcl::ops {

void require_layout(const char* op, const char* field, const RowLayout& layout, int frames) {
  require(layout.row_offset >= 0 && layout.rows_per_window >= layout.row_offset + frames, op,
          std::string(field) + " layout (rows_per_window " +
              std::to_string(layout.rows_per_window) + ", row_offset " +
              std::to_string(layout.row_offset) + ") cannot hold " + std::to_string(frames) +
              " frames per window");
}

}  // namespace sigcl::ops
