#include "ref/cpu_renderer.hpp"
