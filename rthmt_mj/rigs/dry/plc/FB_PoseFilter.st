// Filter of one coordinate of the optical tracker's pose before it drives the loop, as the
// thesis' TwinCAT filter did for QTM's 6-DOF position in the EMT ('a simplified filter in
// TwinCat was developed to reduce noise and large residuals which sometimes lead to an error
// in RIFLEX analysis', thesis 3.5). The thesis gives no listing of that filter; this one is
// the twin's [assumption]: a frame is accepted when it is tracked (not NaN), its residual is
// at most fMaxResidual_mm and it lies within fGate_m + fMaxSpeed_m_per_s x (time since the
// last accepted frame) of that frame; a first-order low-pass at fCutoff_Hz runs every cycle
// on the accepted value, held between frames; bHold flags nHoldCycles without an accepted
// frame, bLostTooLong nTripCycles (named apart from GVL.bTrip, which ReadTracking sets).
// bEnable = FALSE passes the newest tracked frame unfiltered (no gate, no low-pass); a frame
// without the body still holds the last value.
FUNCTION_BLOCK FB_PoseFilter
VAR_INPUT
    nFrame : UDINT; // the tracker's frame counter: a new value is a new frame
    fRaw_m : LREAL; // the frame's coordinate, NaN when the body is not tracked
    fResidual_mm : LREAL; // the frame's 6D residual, NaN when not tracked
    bEnable : BOOL := TRUE;
    fCycle_s : LREAL := 0.001; // the task cycle
    fCutoff_Hz : LREAL := 5.0;
    fMaxResidual_mm : LREAL := 2.0;
    fGate_m : LREAL := 0.01;
    fMaxSpeed_m_per_s : LREAL := 1.0;
    nHoldCycles : UDINT := 60;
    nTripCycles : UDINT := 500;
END_VAR
VAR_OUTPUT
    fPos_m : LREAL; // filtered coordinate (0 until the first accepted frame)
    bValid : BOOL; // a frame has been accepted since the start
    bHold : BOOL; // no accepted frame for more than nHoldCycles: the output holds
    bLostTooLong : BOOL; // no accepted frame for more than nTripCycles
    nAccepted : UDINT;
    nRejected : UDINT; // tracked frames refused by the residual or the jump gate
    nLost : UDINT; // frames without the body (occluded markers)
END_VAR
VAR
    nLastFrame : UDINT;
    fGood_m : LREAL;
    nSince : UDINT; // cycles since the last accepted frame
    bNew : BOOL;
    bGood : BOOL;
    fReach_m : LREAL;
    fAlpha : LREAL;
END_VAR

bNew := nFrame <> nLastFrame;
nLastFrame := nFrame;
IF nSince < 4294967295 THEN
    nSince := nSince + 1;
END_IF
IF bNew THEN
    // NaN compares unequal to itself: the body was not tracked in this frame
    bGood := (fRaw_m = fRaw_m) AND (fResidual_mm = fResidual_mm);
    IF NOT bGood THEN
        nLost := nLost + 1;
    ELSIF bEnable THEN
        fReach_m := fGate_m + fMaxSpeed_m_per_s * UDINT_TO_LREAL(nSince) * fCycle_s;
        IF fResidual_mm > fMaxResidual_mm OR (bValid AND ABS(fRaw_m - fGood_m) > fReach_m) THEN
            bGood := FALSE;
            nRejected := nRejected + 1;
        END_IF
    END_IF
    IF bGood THEN
        IF NOT bValid THEN
            fPos_m := fRaw_m; // start where the body is, not at 0
        END_IF
        fGood_m := fRaw_m;
        bValid := TRUE;
        nSince := 0;
        nAccepted := nAccepted + 1;
    END_IF
END_IF
bHold := nSince > nHoldCycles;
bLostTooLong := nSince > nTripCycles;
IF bValid THEN
    IF bEnable THEN
        fAlpha := 1.0 - EXP(-2.0 * 3.141592653589793 * fCutoff_Hz * fCycle_s);
        fPos_m := fPos_m + fAlpha * (fGood_m - fPos_m);
    ELSE
        fPos_m := fGood_m;
    END_IF
END_IF
END_FUNCTION_BLOCK
