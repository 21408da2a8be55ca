// The core's own Eigen ABI, as it was compiled (rhizodem/core/eigen_abi.h).
#include "rhizodem/core/eigen_abi.h"

namespace rhizodem {

EigenAbi coreEigenAbi() { return RHIZODEM_EIGEN_ABI_HERE; }

}  // namespace rhizodem
