// Added (issue 17): an online stability guard from the energy family of real-time hybrid
// simulation indicators (the tracking indicator of Mercan and Ricles, 2009: the energy the
// lag of the transfer system adds; passivity-based monitoring). Over the same motion it
// compares the energy the actuation puts into the floater, the achieved mooring force
// (fAchieved_N, the rings as SurgeForce combines them) times the floater's surge increments,
// with the energy the numerical mooring puts in: the FEM force the PLC holds (fFemForce_N)
// times the increments of the surge it answers, the surge measured fAge_s before now (the force's age,
// FB_SurgePredictor's measurement); fExtra_N (a feed-forward the PLC adds on purpose, the
// friction compensation) is taken off the achieved force. A passive mooring takes energy
// out; a loop whose delays feed energy in shows as fExcess_J = E_act - E_num, both
// integrated with a leak of fWindow_s. Forces and surges pass the same first-order high-pass
// at fHighPass_Hz before the products [choice: 1 Hz, above the waves (0.2-0.3 Hz on the rig)
// and below the loop's runaways (2-6 Hz): the waves' large, slowly exchanged spring energy
// would otherwise swamp a runaway's start; 0: no filter]. fExcess_J above fWarn_J sets bWarn; above fTrip_J
// for nTripCycles cycles in a row, bTripped. The guard counts only while bArm (RTHMT running
// and the start ramp over); arming restarts the integrals. bEnable = FALSE: nothing is set.
FUNCTION_BLOCK FB_StabilityGuard
VAR_INPUT
    bEnable : BOOL := FALSE;
    bArm : BOOL;
    fAchieved_N : LREAL;
    fSurge_m : LREAL;
    fFemForce_N : LREAL;
    fAge_s : LREAL;
    fExtra_N : LREAL;
    fWindow_s : LREAL := 1.0;
    fHighPass_Hz : LREAL := 1.0;
    fWarn_J : LREAL := 0.015;
    fTrip_J : LREAL := 0.03;
    nTripCycles : INT := 20;
    fCycle_s : LREAL := 0.001;
END_VAR
VAR_OUTPUT
    fExcess_J : LREAL;
    fActuation_J : LREAL;
    fNumerical_J : LREAL;
    fPeak_J : LREAL;
    bWarn : BOOL;
    bTripped : BOOL;
END_VAR
VAR
    hist : ARRAY[0..255] OF LREAL;
    iNew : INT;
    nAge : INT;
    xForce : LREAL; // the surge the held force answers
    fLeak : LREAL;
    nAbove : INT;
    bArmed : BOOL;
    fA : LREAL; // the high-pass's coefficient
    // high-passed signals and their previous inputs: achieved force, surge, FEM force and
    // the surge it answers
    hFa, hXa, hFn, hXn : LREAL;
    pFa, pXa, pFn, pXn : LREAL;
    hXaPrev, hXnPrev : LREAL;
    fFa : LREAL;
END_VAR

iNew := (iNew + 1) MOD 256;
hist[iNew] := fSurge_m;
fLeak := 1.0 - fCycle_s / MAX(fWindow_s, fCycle_s);
IF NOT (bEnable AND bArm) THEN
    bArmed := FALSE;
    bWarn := FALSE;
    nAbove := 0;
    RETURN;
END_IF
nAge := LREAL_TO_INT(fAge_s / fCycle_s);
nAge := MAX(0, MIN(255, nAge));
xForce := hist[(iNew - nAge + 256) MOD 256];
fFa := fAchieved_N - fExtra_N;
IF fHighPass_Hz > 0.0 THEN
    fA := 1.0 / (1.0 + 2.0 * 3.141592653589793 * fHighPass_Hz * fCycle_s);
ELSE
    fA := 1.0;
END_IF
IF NOT bArmed THEN
    bArmed := TRUE;
    fActuation_J := 0.0;
    fNumerical_J := 0.0;
    fPeak_J := 0.0;
    hFa := 0.0; hXa := 0.0; hFn := 0.0; hXn := 0.0;
    IF fHighPass_Hz <= 0.0 THEN
        hFa := fFa; hXa := fSurge_m; hFn := fFemForce_N; hXn := xForce;
    END_IF
    pFa := fFa; pXa := fSurge_m; pFn := fFemForce_N; pXn := xForce;
    hXaPrev := hXa;
    hXnPrev := hXn;
END_IF
IF fHighPass_Hz > 0.0 THEN
    hFa := fA * (hFa + fFa - pFa);
    hXa := fA * (hXa + fSurge_m - pXa);
    hFn := fA * (hFn + fFemForce_N - pFn);
    hXn := fA * (hXn + xForce - pXn);
ELSE
    hFa := fFa; hXa := fSurge_m; hFn := fFemForce_N; hXn := xForce;
END_IF
pFa := fFa; pXa := fSurge_m; pFn := fFemForce_N; pXn := xForce;
// the FEM force the PLC holds against the surge it answers, the achieved force against
// the surge now
fActuation_J := fLeak * fActuation_J + hFa * (hXa - hXaPrev);
fNumerical_J := fLeak * fNumerical_J + hFn * (hXn - hXnPrev);
hXaPrev := hXa;
hXnPrev := hXn;
fExcess_J := fActuation_J - fNumerical_J;
fPeak_J := MAX(fPeak_J, fExcess_J);
bWarn := fExcess_J > fWarn_J;
IF fExcess_J > fTrip_J THEN
    nAbove := nAbove + 1;
ELSE
    nAbove := 0;
END_IF
IF nAbove >= nTripCycles THEN
    bTripped := TRUE;
END_IF
END_FUNCTION_BLOCK
