// Cable-driven mooring of the 2-DOF rig (issue 18): each axis' mooring drive replaced by an
// opposing winch pair (FB_CablePair; surge: left -x, right +x; sway: front -y, back +y), each
// line with a load cell. Called by the task after MAIN: each axis' FB_Axis gives the pull its
// mooring side must give (MooringPull), the axis' pair shares it between its lines.
// GVL.bMooringForceMode tells FB_Axis that no mooring drive takes a position set point. The
// pairs take their axis' mooring control word (GVL.wCtrlWord1, 3) and report on its status
// word (both winches following) and ring (their measured net pull).
PROGRAM MooringCable2D
VAR
    fCellLeft AT %I* : REAL; // N, the surge lines' tensions
    fCellRight AT %I* : REAL;
    fCellFront AT %I* : REAL; // N, the sway lines'
    fCellBack AT %I* : REAL;
    diRateLeft AT %Q* : DINT; // drum rate set points, 1e-6 rad/s per bit (pay-out positive)
    diRateRight AT %Q* : DINT;
    diRateFront AT %Q* : DINT;
    diRateBack AT %Q* : DINT;
    // the twin writes these from actuation.* at start-up (rthmt_mj/loop/plc_constants.py)
    bForceLoop : BOOL := TRUE;
    bVelocityFF : BOOL := TRUE;
    fPretension : LREAL := 30.0; // N
    fMinTension : LREAL := 5.0; // N
    fCableStiffness : LREAL := 2000.0; // N/m
    fAdmittance : LREAL := 0.05; // m/s per N
    fDrumRadius : LREAL := 0.025; // m
    fRateMax : LREAL := 2.0; // m/s of line
    fbSurge, fbSway : FB_CablePair;
END_VAR

GVL.bMooringForceMode := TRUE;
fbSurge(bEnable := GVL.wStatus1.3 AND NOT GVL.bTrip, bForceLoop := bForceLoop,
        bVelocityFF := bVelocityFF, fNet := MAIN.SurgeMooringPull,
        fCellLeft := REAL_TO_LREAL(fCellLeft), fCellRight := REAL_TO_LREAL(fCellRight),
        fPos := MAIN.Surge, fPretension := fPretension, fMinTension := fMinTension,
        fCableStiffness := fCableStiffness, fAdmittance := fAdmittance,
        fDrumRadius := fDrumRadius, fRateMax := fRateMax);
fbSway(bEnable := GVL.wStatus3.3 AND NOT GVL.bTrip, bForceLoop := bForceLoop,
       bVelocityFF := bVelocityFF, fNet := MAIN.SwayMooringPull,
       fCellLeft := REAL_TO_LREAL(fCellFront), fCellRight := REAL_TO_LREAL(fCellBack),
       fPos := MAIN.Sway, fPretension := fPretension, fMinTension := fMinTension,
       fCableStiffness := fCableStiffness, fAdmittance := fAdmittance,
       fDrumRadius := fDrumRadius, fRateMax := fRateMax);
diRateLeft := fbSurge.diRateLeft;
diRateRight := fbSurge.diRateRight;
diRateFront := fbSway.diRateLeft;
diRateBack := fbSway.diRateRight;
END_PROGRAM
