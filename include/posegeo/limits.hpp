#pragma once
// Moved to the core layer's folder: include "posegeo/core/limits.hpp". This
// forwarding header stays for one release.
#include "posegeo/core/limits.hpp"
