// Added (issue 17): an online estimate of the carriage's kinetic friction, so that the
// friction feed-forward need not be told the answer. The carriage obeys m a = F_net + F_f,
// F_net = HoyreKraftring - VenstreKraftring the springs' force on it (the rings), F_f the
// friction, -F_c sign(v) while it slides. While it slides faster than fMinSpeed_m_per_s, each
// cycle gives a sample sign(v) (F_net - m a) of F_c; the estimate follows the samples with
// the time constant fAdapt_s, starting from fInitial_N (the value the operator gives). v and
// a come from the carriage encoder (fSurge_m) through a second-order filter (fFilter_Hz,
// damping 0.7); F_net through the same filter, so that both carry the same lag. fMass_kg is
// the carriage's mass (weighed). Samples while |a| exceeds fMaxAccel_m_per_s2 are skipped
// (a mass error there would dominate). The estimate is clamped to 0 .. fMax_N.
FUNCTION_BLOCK FB_FrictionEstimator
VAR_INPUT
    fNetForce_N : LREAL; // springs' force on the carriage along +x (rings)
    fSurge_m : LREAL;
    bEnable : BOOL := FALSE;
    fInitial_N : LREAL := 3.4;
    fMass_kg : LREAL := 15.0;
    fMinSpeed_m_per_s : LREAL := 0.02;
    fMaxAccel_m_per_s2 : LREAL := 5.0;
    fAdapt_s : LREAL := 2.0;
    fFilter_Hz : LREAL := 10.0;
    fMax_N : LREAL := 50.0;
    fCycle_s : LREAL := 0.001;
END_VAR
VAR_OUTPUT
    fEstimate_N : LREAL;
    fSample_N : LREAL;
    nSamples : UDINT;
END_VAR
VAR
    xP, xV, xA : LREAL;
    fP, fV : LREAL;
    w, acc : LREAL;
    bStarted : BOOL;
END_VAR

w := 2.0 * 3.141592653589793 * fFilter_Hz;
IF NOT bStarted THEN
    xP := fSurge_m;
    fP := fNetForce_N;
    fEstimate_N := fInitial_N;
    bStarted := TRUE;
END_IF
acc := w * w * (fSurge_m - xP) - 1.4 * w * xV;
xV := xV + acc * fCycle_s;
xP := xP + xV * fCycle_s;
xA := acc;
acc := w * w * (fNetForce_N - fP) - 1.4 * w * fV;
fV := fV + acc * fCycle_s;
fP := fP + fV * fCycle_s;
IF NOT bEnable THEN
    fEstimate_N := fInitial_N;
ELSIF ABS(xV) > fMinSpeed_m_per_s AND ABS(xA) < fMaxAccel_m_per_s2 THEN
    IF xV > 0.0 THEN
        fSample_N := fP - fMass_kg * xA;
    ELSE
        fSample_N := fMass_kg * xA - fP;
    END_IF
    fEstimate_N := fEstimate_N + (fSample_N - fEstimate_N) * fCycle_s / MAX(fAdapt_s, fCycle_s);
    fEstimate_N := MAX(0.0, MIN(fMax_N, fEstimate_N));
    nSamples := nSamples + 1;
END_IF
END_FUNCTION_BLOCK
