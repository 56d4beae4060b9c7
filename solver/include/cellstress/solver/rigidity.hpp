#pragma once
// Rigidity of the contact network: rank of the equilibrium matrix with
// SuiteSparseQR's rank-revealing sparse QR.
//
// Input: an Engine (positions, pair list, last forces: a contact is a pair
// with fn > 0). Only the backbone (backbone.hpp) is analysed; rattlers are
// excluded, with their contacts.
// The equilibrium matrix A has one row per force and torque balance of a
// backbone disc (3 per disc; 2 when frictionless, where torques vanish
// identically) and one column per force unknown: the normal force of each
// contact, plus the tangential force of each sticking contact. A sliding
// contact (|ft| at mu fn, within 1e-9) has one unknown, fn, whose column is
// its force direction -n + s mu t with the torques it exerts. A f = 0 are
// the force and torque balances.
// Output: degrees of freedom (rows), constraints (columns), rank r;
// states of self-stress = columns - r (force networks in equilibrium with
// no load); floppy modes = rows - r - 2: motions that no contact resists to
// first order, less the two global translations of the torus, which are
// the only trivial modes excluded (the box is held fixed). Isostatic: no
// floppy mode and exactly one state of self-stress (the one carrying the
// load of the fixed box).

#include "cellstress/solver/engine.hpp"

namespace cellstress::solver {

struct RigidityOptions {
  bool frictionless = false;  // normal forces only, torque rows dropped
  int min_contacts = 2;       // rattler threshold of the backbone
  // SuiteSparseQR's column-norm tolerance of the rank decision; negative:
  // its default, 20 (rows + columns) eps max column norm (the columns are
  // unit vectors in the forces, torques per mean radius).
  double tolerance = -1;
};

struct RigidityReport {
  long discs = 0;          // backbone discs
  long rattlers = 0;       // excluded discs
  long contacts = 0;       // backbone contacts
  long sliding = 0;        // of which at the Coulomb limit (frictional analysis)
  long dof = 0;            // rows of A
  long constraints = 0;    // columns of A
  long rank = 0;
  long trivial_modes = 0;  // global translations excluded from the floppy modes (2)
  long floppy_modes = 0;
  long self_stress = 0;
  bool isostatic = false;
  double tolerance_used = 0;
};

RigidityReport analyse_rigidity(const Engine& engine, const RigidityOptions& options = {});

}  // namespace cellstress::solver
