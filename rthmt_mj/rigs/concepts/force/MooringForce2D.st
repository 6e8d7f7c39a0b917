// Force-controlled mooring drives of the 2-DOF rig (issue 18; thesis ch. 10, further work):
// each axis' mooring drive (1 surge, 3 sway) in torque mode on a stiff load link whose load
// cell is the axis' mooring ring (GVL.Ring1, GVL.Ring3). Called by the task after MAIN: each
// axis' FB_Axis gives the pull its mooring side must give (MooringPull: the environmental
// spring's base force less the ramped FEM force), one FB_MooringForce per axis closes on the
// cell. GVL.bMooringForceMode tells FB_Axis that its mooring drive takes no position set
// point (its set-point check then watches the drive's actual position).
PROGRAM MooringForce2D
VAR
    diForceSurge AT %Q* : DINT; // drive 1's force set point, fForceBit N per bit
    diForceSway AT %Q* : DINT; // drive 3's
    // the twin writes these from actuation.* at start-up (rthmt_mj/loop/plc_constants.py)
    fForceBit : LREAL := 0.001; // N per bit
    bForceLoop : BOOL := TRUE; // FALSE: open loop (set point straight to the drives)
    fKp : LREAL := 0.0;
    fKi : LREAL := 20.0; // 1/s
    fForceMax : LREAL := 287.0; // N, the AL3806's continuous force
    fbSurge, fbSway : FB_MooringForce;
END_VAR

GVL.bMooringForceMode := TRUE;
fbSurge(bEnable := GVL.wStatus1.3 AND NOT GVL.bTrip, bClosed := bForceLoop,
        fTensionSet := MAIN.SurgeMooringPull, fLoadCell := REAL_TO_LREAL(GVL.Ring1),
        fKp := fKp, fKi := fKi, fForceMax := fForceMax, fForceBit := fForceBit);
fbSway(bEnable := GVL.wStatus3.3 AND NOT GVL.bTrip, bClosed := bForceLoop,
       fTensionSet := MAIN.SwayMooringPull, fLoadCell := REAL_TO_LREAL(GVL.Ring3),
       fKp := fKp, fKi := fKi, fForceMax := fForceMax, fForceBit := fForceBit);
diForceSurge := fbSurge.diForceCmd;
diForceSway := fbSway.diForceCmd;
END_PROGRAM
