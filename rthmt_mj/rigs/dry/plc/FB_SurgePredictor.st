// Added (issue 17, compensator a): polynomial extrapolation of the surge sent to the FEM
// (Horiuchi et al., 1999): a polynomial of order nOrder (1 to 3) through the newest nOrder + 1
// samples of fIn_m, nSpacing cycles apart, evaluated fHorizon_s ahead, in Newton's backward
// form x0 + r D1 + r (r + 1) / 2 D2 + r (r + 1) (r + 2) / 6 D3 (r = horizon / spacing, the
// variable fSteps: R is an IL keyword TwinCAT refuses as a name; Dk the k-th backward
// difference; no loop, so the scan's time is fixed). The
// horizon is the loop delay MEASURED by the PLC (bMeasured): every cycle the age of the force
// it holds, fPlcTime_s - fStamp_s + fStampLead_s, low-passed over fAgeFilter_s. fStamp_s is
// the time stamp the numerical side writes with each force (MAIN.HlATime, model time);
// fStampLead_s is how much later the stamp is than the surge measurement the force answers:
// the link's own predictor inside each FEM sub-step sets it (the twin writes it from
// link.substep_prediction: "linear" extrapolates sub-step j by j h, so each force answers
// the surge h before its stamp; "hold" sends every sub-step the same surge, (n + 1) h / 2 on
// average, n sub-steps of h). bMeasured = FALSE: the fixed fHorizonFixed_s. bEnable = FALSE
// passes fIn_m through unchanged (the history and the age are kept up to date).
FUNCTION_BLOCK FB_SurgePredictor
VAR_INPUT
    fIn_m : LREAL; // the surge to send, one sample per cycle
    bEnable : BOOL := FALSE;
    nOrder : INT := 2; // 1 to 3 (clamped)
    nSpacing : INT := 8; // cycles between the polynomial's samples (1 to 42)
    bMeasured : BOOL := TRUE;
    fHorizonFixed_s : LREAL := 0.004;
    fPlcTime_s : LREAL; // the PLC's clock
    fStamp_s : LREAL; // time stamp of the force held now, model time
    fStampLead_s : LREAL := 0.004;
    fAgeFilter_s : LREAL := 1.0;
    fHorizonMax_s : LREAL := 0.05; // the horizon is clamped to 0 .. this
    fCycle_s : LREAL := 0.001;
END_VAR
VAR_OUTPUT
    fOut_m : LREAL;
    fHorizon_s : LREAL;
    fAge_s : LREAL; // measured mean age of the held force
    bReady : BOOL; // enough history for the polynomial
END_VAR
VAR
    hist : ARRAY[0..127] OF LREAL;
    iNew : INT;
    nFilled : INT;
    nOrd : INT;
    nSp : INT;
    fSteps : LREAL;
    x0, x1, x2, x3 : LREAL;
    fAgeNow : LREAL;
    bAgeStarted : BOOL;
END_VAR

iNew := (iNew + 1) MOD 128;
hist[iNew] := fIn_m;
IF nFilled < 128 THEN
    nFilled := nFilled + 1;
END_IF
nOrd := MAX(1, MIN(3, nOrder));
nSp := MAX(1, MIN(42, nSpacing));
// the measured age of the force the PLC holds (a stamp of 0: no force yet)
IF fStamp_s > 0.0 THEN
    fAgeNow := fPlcTime_s - fStamp_s + fStampLead_s;
    IF NOT bAgeStarted THEN
        fAge_s := fAgeNow;
        bAgeStarted := TRUE;
    ELSE
        fAge_s := fAge_s + (fAgeNow - fAge_s) * fCycle_s / MAX(fAgeFilter_s, fCycle_s);
    END_IF
END_IF
IF bMeasured THEN
    fHorizon_s := fAge_s;
ELSE
    fHorizon_s := fHorizonFixed_s;
END_IF
fHorizon_s := MAX(0.0, MIN(fHorizonMax_s, fHorizon_s));
bReady := nFilled > nOrd * nSp;
IF bEnable AND bReady THEN
    fSteps := fHorizon_s / (INT_TO_LREAL(nSp) * fCycle_s);
    x0 := hist[iNew];
    x1 := hist[(iNew - nSp + 128) MOD 128];
    fOut_m := x0 + fSteps * (x0 - x1);
    IF nOrd >= 2 THEN
        x2 := hist[(iNew - 2 * nSp + 256) MOD 128];
        fOut_m := fOut_m + fSteps * (fSteps + 1.0) / 2.0 * (x0 - 2.0 * x1 + x2);
    END_IF
    IF nOrd >= 3 THEN
        x3 := hist[(iNew - 3 * nSp + 256) MOD 128];
        fOut_m := fOut_m + fSteps * (fSteps + 1.0) * (fSteps + 2.0) / 6.0 * (x0 - 3.0 * x1 + 3.0 * x2 - x3);
    END_IF
ELSE
    fOut_m := fIn_m;
END_IF
END_FUNCTION_BLOCK
