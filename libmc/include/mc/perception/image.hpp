// A row-major image of plain values, row 0 at the top.
#pragma once

#include <cstddef>
#include <vector>

namespace mc {

template <class T>
struct Image {
  int width = 0, height = 0;
  std::vector<T> data;

  void resize(int w, int h, T fill = T()) {
    width = w;
    height = h;
    data.assign(static_cast<size_t>(w) * h, fill);
  }
  // Sizes the image for a new frame of the same size without touching its pixels (a frame's
  // worth of memory bandwidth saved); a new size fills it with `fill`.
  void reshape(int w, int h, T fill = T()) {
    if (w != width || h != height || data.size() != static_cast<size_t>(w) * h) resize(w, h, fill);
  }
  size_t size() const { return data.size(); }
  T& operator()(int u, int v) { return data[static_cast<size_t>(v) * width + u]; }
  const T& operator()(int u, int v) const { return data[static_cast<size_t>(v) * width + u]; }
};

}  // namespace mc
