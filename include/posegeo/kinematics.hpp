#pragma once
// Moved to the kinematics layer's folder: include "posegeo/kinematics/kinematics.hpp". This
// forwarding header stays for one release.
#include "posegeo/kinematics/kinematics.hpp"
