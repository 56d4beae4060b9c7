#pragma once
// The contact law lives in cellstress/mechanics/contact_law.hpp; the solver
// takes its names from there.
#include "cellstress/mechanics/contact_law.hpp"

namespace cellstress::solver {
using mechanics::LinearCoulombLaw;
using mechanics::PairForce;
using mechanics::PairForceOf;
using mechanics::PairMotion;
using mechanics::PairMotionOf;
using mechanics::Vec4;
}  // namespace cellstress::solver
