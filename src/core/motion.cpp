#include "posegeo/core/motion.hpp"

#include <cmath>

#include "posegeo/core/error.hpp"

namespace posegeo {

Motion retarget(const Motion& motion, const Skeleton& from, const Skeleton& to) {
  std::string why;
  if (!same_topology(from, to, &why))
    throw InputError(motion.source, 0,
                     "skeleton " + from.source + " does not match " + to.source + ": " + why);
  if (motion.dofs() != from.dofs)
    throw InputError(motion.source, 0, "motion has " + std::to_string(motion.dofs()) +
                                           " dofs, its skeleton " + std::to_string(from.dofs));
  Motion out = motion;
  out.theta.resize(motion.frames(), to.dofs);
  if (motion.frames() == 0) return out;  // (col() of an empty matrix offsets a null pointer)
  for (const Bone& bt : to.bones) {
    const Bone& bf = from.bones[from.find_bone(bt.name)];
    for (std::size_t k = 0; k < bt.dofs.size(); ++k)
      out.theta.col(bt.dof_offset + k) = motion.theta.col(bf.dof_offset + k);
  }
  return out;
}

}  // namespace posegeo
