#pragma once
// Moved to the measures layer's folder: include "posegeo/measures/geodesic.hpp". This
// forwarding header stays for one release.
#include "posegeo/measures/geodesic.hpp"
