#pragma once
// The Zajac Hill-type muscle (inelastic tendon, no series elasticity), exactly as the
// seed gives it:
//   L_F = (L_M - L_TS) / cos(alpha),  dL_F = dL_M,  V_max = L_F0 / tau_max
//   F_M = F_max cos(alpha) (afl(L_F/L_F0) fv(dL_F/V_max) a + pfl(L_F/L_F0) + eta dL_F/V_max)
// with the curve values afl, pfl, fv clamped at zero (cubic splines ring slightly negative
// beside their flat stretches; muscle elements only pull).
#include <cmath>

#include "sinew/model/Model.h"
#include "sinew/model/NaturalCubicSpline.h"

namespace sinew::physiology {

struct ZajacState {
    double fiberLength = 0;            // L_F
    double fiberVelocity = 0;          // dL_F/dt
    double maxShorteningVelocity = 0;  // V_max
    double normalizedFiberLength = 0;  // L_F / L_F0
    double normalizedVelocity = 0;     // dL_F / V_max
    double afl = 0, pfl = 0, fv = 0;
    // F_M = activeForcePerActivation * a + passiveForce
    double activeForcePerActivation = 0;  // F_max cos(alpha) afl fv
    double passiveForce = 0;              // F_max cos(alpha) (pfl + eta dL_F/V_max)
    double force(double activation) const {
        return activeForcePerActivation * activation + passiveForce;
    }
};

class ZajacMuscle {
public:
    ZajacMuscle(const model::ZajacParameters& p, const model::NaturalCubicSpline& afl,
                const model::NaturalCubicSpline& pfl, const model::NaturalCubicSpline& fv)
        : p_(p), cosAlpha_(std::cos(p.pennationAngle)), afl_(&afl), pfl_(&pfl), fv_(&fv) {}

    // Everything the force law needs at musculotendon length L_M and rate dL_M.
    ZajacState evaluate(double length, double velocity) const;
    double force(double length, double velocity, double activation) const {
        return evaluate(length, velocity).force(activation);
    }
    // The activation that makes force F at this state (inverts the affine map).
    // Returns NaN when the active part vanishes (afl*fv == 0).
    double activationForForce(double length, double velocity, double force) const;

    const model::ZajacParameters& parameters() const { return p_; }

private:
    model::ZajacParameters p_;
    double cosAlpha_;  // evaluated several times per integrator step
    const model::NaturalCubicSpline* afl_;
    const model::NaturalCubicSpline* pfl_;
    const model::NaturalCubicSpline* fv_;
};

}  // namespace sinew::physiology
