#include "render/brute.h"
