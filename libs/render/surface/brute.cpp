#include "render/surface/brute.h"
