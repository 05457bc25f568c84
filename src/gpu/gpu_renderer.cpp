#include "gpu/gpu_renderer.hpp"
