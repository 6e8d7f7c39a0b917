// Added (issue 17, compensator c): an adaptive compensator of the mooring drive after the
// adaptive time-series (ATS) compensator of Chae, Kazemibidokhti and Ricles (2013): the
// drive's inverse is identified online as u = b + a0 y + a1 dy/dt, u the set point the
// drive was sent (fCommand_m), y its measured position (fMeasured_m), both about fRef (the
// drive's position when the block is enabled); a0 is the inverse of its gain, a1 / a0 its
// delay. The paper's moving-window least squares is done here as recursive least squares
// with forgetting fForget (a window of about fCycle_s / (1 - fForget)), updated only while
// the drive moves faster than fMinSpeed_m_per_s (no excitation, no update: the estimate
// holds). u and y pass the same second-order filter (fFilter_Hz, damping 0.7), which gives
// the rate and leaves the relation between them unchanged. The compensation is that
// inverse applied to the desired drive position x_d* (fDesired_m, see FB_DriveFeedForward):
// with SurgeForce's r = (1 - k1/S) x_d + (k1/S) x_d*, adding (1/G - 1) x_d* = (a0 - 1) x_d*
// + a1 dx_d*/dt makes x_d = x_d*. The estimates are clamped to 1/fGainMax .. 1/fGainMin
// (a0) and 0 .. fDelayMax_s (a1 / a0). The regressors are scaled (rate times T0) and the
// 3 x 3 update written out (no loop: the scan's time is fixed). bEnable = FALSE: fLead_m = 0
// and no update; enabling restarts the estimate from a0 = 1, a1 = fDelay0_s.
FUNCTION_BLOCK FB_AdaptiveComp
VAR_INPUT
    fCommand_m : LREAL; // the set point the drive is following now
    fMeasured_m : LREAL; // the drive's actual position
    fDesired_m : LREAL; // x_d*
    bEnable : BOOL := FALSE;
    fDelay0_s : LREAL := 0.01; // the first guess of a1 (a0 starts at 1)
    fForget : LREAL := 0.9998; // ~5 s window at 1 ms
    fP0 : LREAL := 100.0; // initial covariance (scaled regressors, metres)
    fMinSpeed_m_per_s : LREAL := 0.002;
    fFilter_Hz : LREAL := 15.0;
    fGainMin : LREAL := 0.5;
    fGainMax : LREAL := 2.0;
    fDelayMax_s : LREAL := 0.05;
    fMaxLead_m : LREAL := 0.02;
    fCycle_s : LREAL := 0.001;
END_VAR
VAR_OUTPUT
    fLead_m : LREAL;
    fA0 : LREAL := 1.0;
    fA1_s : LREAL;
    fGain : LREAL := 1.0; // 1 / a0
    fDelay_s : LREAL; // a1 / a0
    nUpdates : UDINT;
END_VAR
VAR CONSTANT
    T0 : LREAL := 0.01; // regressor scaling (s)
END_VAR
VAR
    // second-order filters: position and rate of y, u and x_d*
    yP, yV, uP, uV, dP, dV : LREAL;
    w, acc : LREAL;
    th0, th1, th2 : LREAL; // b, a0, a1 / T0
    // the covariance, symmetric: P00 P01 P02 / P11 P12 / P22
    P00, P01, P02, P11, P12, P22 : LREAL;
    f0, f1, f2 : LREAL; // the regressors
    q0, q1, q2 : LREAL; // P phi
    den, e, g0, g1, g2 : LREAL;
    fRef : LREAL;
    bStarted, bWasEnabled : BOOL;
END_VAR

w := 2.0 * 3.141592653589793 * fFilter_Hz;
IF NOT bStarted THEN
    yP := fMeasured_m;
    uP := fCommand_m;
    dP := fDesired_m;
    bStarted := TRUE;
END_IF
acc := w * w * (fMeasured_m - yP) - 1.4 * w * yV;
yV := yV + acc * fCycle_s;
yP := yP + yV * fCycle_s;
acc := w * w * (fCommand_m - uP) - 1.4 * w * uV;
uV := uV + acc * fCycle_s;
uP := uP + uV * fCycle_s;
acc := w * w * (fDesired_m - dP) - 1.4 * w * dV;
dV := dV + acc * fCycle_s;
dP := dP + dV * fCycle_s;

IF bEnable AND NOT bWasEnabled THEN
    fRef := yP;
    th0 := uP - yP;
    th1 := 1.0;
    th2 := fDelay0_s / T0;
    P00 := fP0; P11 := fP0; P22 := fP0;
    P01 := 0.0; P02 := 0.0; P12 := 0.0;
END_IF
bWasEnabled := bEnable;

IF bEnable THEN
    IF ABS(yV) > fMinSpeed_m_per_s THEN
        f0 := 1.0;
        f1 := yP - fRef;
        f2 := yV * T0;
        q0 := P00 * f0 + P01 * f1 + P02 * f2;
        q1 := P01 * f0 + P11 * f1 + P12 * f2;
        q2 := P02 * f0 + P12 * f1 + P22 * f2;
        den := fForget + f0 * q0 + f1 * q1 + f2 * q2;
        e := (uP - fRef) - (th0 * f0 + th1 * f1 + th2 * f2);
        g0 := q0 / den;
        g1 := q1 / den;
        g2 := q2 / den;
        th0 := th0 + g0 * e;
        th1 := th1 + g1 * e;
        th2 := th2 + g2 * e;
        P00 := (P00 - g0 * q0) / fForget;
        P01 := (P01 - g0 * q1) / fForget;
        P02 := (P02 - g0 * q2) / fForget;
        P11 := (P11 - g1 * q1) / fForget;
        P12 := (P12 - g1 * q2) / fForget;
        P22 := (P22 - g2 * q2) / fForget;
        nUpdates := nUpdates + 1;
    END_IF
    fA0 := MAX(1.0 / fGainMax, MIN(1.0 / fGainMin, th1));
    fA1_s := MAX(0.0, MIN(fDelayMax_s * fA0, th2 * T0));
    fGain := 1.0 / fA0;
    fDelay_s := fA1_s / fA0;
    fLead_m := (fA0 - 1.0) * (dP - fRef) + fA1_s * dV;
    fLead_m := MAX(-fMaxLead_m, MIN(fMaxLead_m, fLead_m));
ELSE
    fLead_m := 0.0;
END_IF
END_FUNCTION_BLOCK
