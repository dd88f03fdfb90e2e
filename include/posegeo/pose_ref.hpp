#pragma once
// Moved to the core layer's folder: include "posegeo/core/pose_ref.hpp". This
// forwarding header stays for one release.
#include "posegeo/core/pose_ref.hpp"
