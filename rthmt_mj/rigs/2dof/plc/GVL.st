// Global variables of the 2-DOF rig's PLC: the 1-DOF rig (../st) duplicated for sway, as the
// thesis proposes (ch. 10), written with one function block per axis instead of one program
// per drive; qualified_only, TwinCAT 3's default for a new GVL. Drive n: 1 surge mooring (left), 2 surge environmental (right), 3 sway mooring
// (front, -y), 4 sway environmental (back, +y).
{attribute 'qualified_only'}
VAR_GLOBAL
    wCtrlWord1 AT %Q* : UINT;
    diTarget1 AT %Q* : DINT;
    wStatus1 AT %I* : UINT;
    diPos1 AT %I* : DINT;
    wCtrlWord2 AT %Q* : UINT;
    diTarget2 AT %Q* : DINT;
    wStatus2 AT %I* : UINT;
    diPos2 AT %I* : DINT;
    wCtrlWord3 AT %Q* : UINT;
    diTarget3 AT %Q* : DINT;
    wStatus3 AT %I* : UINT;
    diPos3 AT %I* : DINT;
    wCtrlWord4 AT %Q* : UINT;
    diTarget4 AT %Q* : DINT;
    wStatus4 AT %I* : UINT;
    diPos4 AT %I* : DINT;
    // carriage encoders, 1 um per bit, counting negative (as LM10 of the 1-DOF rig, C.5)
    SurgeCounts AT %I* : UDINT;
    SwayCounts AT %I* : UDINT;
    // force rings, one per spring (N)
    Ring1 AT %I* : REAL;
    Ring2 AT %I* : REAL;
    Ring3 AT %I* : REAL;
    Ring4 AT %I* : REAL;
    scaleDisp : LREAL := 30; // as ../st/GVL.st; the twin writes the scenario's scales
    startRTHMT : BOOL := FALSE;
    runRTHMT : BOOL := FALSE;
    bDrivesOn : BOOL := FALSE;
    bTrip : BOOL := FALSE;
    // the mooring drives are force-controlled (an actuation concept's program, called after
    // MAIN, sets it every scan): FB_Axis then asks no position of them
    bMooringForceMode : BOOL := FALSE;
    // TripCause: 1/2 surge mooring/environmental set point beyond its limit, 11/12 the same
    // for sway, 5 surge or 15 sway beyond +-AxisLimit, 6 link fault, 7 link watchdog,
    // 8 surge or 18 sway: a NaN force or position (the set points hold)
    TripCause : INT := 0;
END_VAR
