#pragma once
// RAII owners for the Open Dynamics Engine's C handles. Private to the robot's
// sources: public headers never expose ODE, which libstsp links privately.
#include <ode/ode.h>

#include <memory>
#include <type_traits>

#if !defined(dDOUBLE)
#error "the robot code assumes ODE built in double precision (dDOUBLE), as Debian's libode-dev is"
#endif

namespace stsp::robot::ode {

// dInitODE2/dCloseODE manage process-wide library state. A function-local
// static initialises it exactly once (thread-safe since C++11) and closes it at
// exit, after every World (worlds are never static) is gone. ODE may keep
// per-thread caches as well, so every World also allocates them for the thread
// that creates it; that call is idempotent.
void ensure_initialised();
// Messages ODE has issued on this thread so far (see world.cpp).
long messages();

struct WorldDeleter { void operator()(dxWorld* w) const { dWorldDestroy(w); } };
struct SpaceDeleter { void operator()(dxSpace* s) const { dSpaceDestroy(s); } };
struct JointGroupDeleter { void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); } };
struct BodyDeleter { void operator()(dxBody* b) const { dBodyDestroy(b); } };
struct GeomDeleter { void operator()(dxGeom* g) const { dGeomDestroy(g); } };
struct JointDeleter { void operator()(dxJoint* j) const { dJointDestroy(j); } };
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
};

using World = std::unique_ptr<dxWorld, WorldDeleter>;
// A space is created with cleanup off, so that destroying it does not destroy
// the geoms that own themselves below; members are declared so that geoms
// die before their space.
using Space = std::unique_ptr<dxSpace, SpaceDeleter>;
using JointGroup = std::unique_ptr<dxJointGroup, JointGroupDeleter>;
using Body = std::unique_ptr<dxBody, BodyDeleter>;
using Geom = std::unique_ptr<dxGeom, GeomDeleter>;
using Joint = std::unique_ptr<dxJoint, JointDeleter>;
// ODE steps every world with one process-wide threading object unless a
// world has its own; worlds stepped in parallel threads each need one. It
// must outlive its world (declare it before the world).
using Threading = std::unique_ptr<dxThreadingImplementation, ThreadingDeleter>;

}  // namespace stsp::robot::ode
