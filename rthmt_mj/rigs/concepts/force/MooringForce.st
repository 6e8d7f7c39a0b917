// Force-controlled mooring drive (issue 18; thesis ch. 10, further work): the left drive runs
// in torque mode, joined to the carriage by a stiff load link with a load cell. Called by the
// task after MAIN. The mooring force SurgeForce asks (ForceTarget, the FEM's force, ramped by
// GVL.rampfactor) and the environmental spring's base force (SurgeForce.Fx2Base) give the
// link's tension set point; FB_MooringForce closes FB_ForceLoop on the load cell and gives the
// drive its force as a DINT of fForceBit N per bit. The drive's position set point is not used
// in torque mode: GVL.motorpos1 is parked at the drive's actual position, so that DriveCommandsLeft's set-point
// check (trip cause 1) watches the position.
PROGRAM MooringForce
VAR
    fLoadCell AT %I* : REAL; // N, the link's tension (pulls the carriage towards -x)
    diForceCmd AT %Q* : DINT; // the drive's force set point, fForceBit N per bit
    // the twin writes these from actuation.* at start-up (rthmt_mj/loop/plc_constants.py)
    fForceBit : LREAL := 0.001; // N per bit
    bForceLoop : BOOL := TRUE; // FALSE: open loop (set point straight to the drive)
    fKp : LREAL := 0.0;
    fKi : LREAL := 20.0; // 1/s
    fForceMax : LREAL := 287.0; // N, the AL3806's continuous force
    fbDrive : FB_MooringForce; // the force loop on the load cell (as the 2-DOF rig's per axis)
    fTensionSet : LREAL; // N
END_VAR

fTensionSet := SurgeForce.Fx2Base - GVL.rampfactor * SurgeForce.ForceTarget;
fbDrive(bEnable := DriveCommandsLeft.bFollowing1 AND NOT GVL.bTrip, bClosed := bForceLoop,
        fTensionSet := fTensionSet, fLoadCell := REAL_TO_LREAL(fLoadCell), fKp := fKp,
        fKi := fKi, fForceMax := fForceMax, fForceBit := fForceBit);
diForceCmd := fbDrive.diForceCmd;
GVL.motorpos1 := 0.5 * DINT_TO_LREAL(GVL.PosDrive1);
END_PROGRAM
