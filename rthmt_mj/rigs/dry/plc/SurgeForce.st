// Mooring drive set point from the FEM force (thesis appendix C.6), completed and corrected.
PROGRAM SurgeForce
VAR
//[m]
Force, x1, x2, Fx1, Fx2, SumForce, temp, dx, dF, scopeDiff,
motorpoScaled : LREAL;
springstiff : LREAL := 95.8;
// the twin writes springstiff1/2, springOffset1/2 and FrictionComp from the scenario at
// start-up, as the operator sets them in TwinCAT (rthmt_mj/loop/plc_constants.py)
springstiff1 : LREAL := 60.9; // listing: 60 (nominal); 60.9 N/m measured (thesis 6)
springOffset1 : LREAL := 0.312;
springOffset2 : LREAL := 0.355;

//Kraftringer
VenstreKraftring AT %I* : REAL; // listing declared both rings AT %I* in one line
HoyreKraftring AT %I* : REAL;

// Added: spring-offset calibration against the force rings (appendix E)
bCalibrate : BOOL := FALSE;
// Added: the environmental drive's rest position (m), taken when RTHMT starts, and the
// right spring's force with that drive at rest: the mooring drive balances this, not the
// wave force the environmental drive adds
SumMooring : LREAL;
startEdge : R_TRIG;
// Added: friction compensation, a feed-forward of the carriage's measured Coulomb friction
// (thesis 8.1 and 9 ask for a damping model); the springs pull along the motion by it
bFrictionComp : BOOL := FALSE;
FrictionComp : LREAL := 3.40; // N, kinetic friction at 15 kg (thesis table 8.1)
vDeadband : LREAL := 0.005; // m/s: below this the carriage counts as still
vSurge, surgePrev : LREAL;
// Added (issue 17): an online estimate of the friction (FB_FrictionEstimator) used instead of
// FrictionComp, which is then only its start value; CarriageMass_kg: the weighed carriage
bFrictionEst : BOOL := FALSE;
CarriageMass_kg : LREAL := 15.0;
fbFricEst : FB_FrictionEstimator;
FrictionUsed : LREAL;
// Added (issue 17): the mooring drive's compensators (b) FB_DriveFeedForward and (c)
// FB_AdaptiveComp, on the drive position that gives the force target (DriveDesired_m);
// their lead is added to the set point (0 when both are off)
bDriveFF : BOOL := FALSE;
DriveLag_s : LREAL := 0.0133;
bAdaptiveComp : BOOL := FALSE;
fbDriveFF : FB_DriveFeedForward;
fbAdaptive : FB_AdaptiveComp;
DriveDesired_m, DriveLead_m : LREAL;
// Added: the drives' actual positions in metres (20 000 bit per mm, C.6 line 16)
PosDrive1_m : LREAL;
END_VAR
VAR_OUTPUT
// Added: what MAIN (the stability guard) and the concepts' programs read of this program, as
// outputs (a read of another program's VAR is TwinCAT's static-analysis warning SA0102);
// the listing declared SumKraft and springstiff2 in the VAR block above
SumKraft : LREAL;
springstiff2 : LREAL := 60.9; // listing: 60
EnvDrivePos0 : LREAL;
Fx2Base : LREAL;
FricFF, ForceTarget : LREAL;
PosDrive2_m : LREAL;
END_VAR

//Force and spring calculations
// Added: DriveCommandsRight runs after this program in MAIN, so the right drive's position
// is taken from its process image here, not from last cycle's PosDrive2
GVL.PosDrive2 := GVL.diPosActualValue2;
// Added: a NaN force from the numerical side or a NaN surge trips the rig (cause 8) and the
// set point holds where it was (a NaN would reach LREAL_TO_DINT and the drive)
IF GVL.FromJava <> GVL.FromJava OR GVL.Surgepos <> GVL.Surgepos THEN
    IF NOT GVL.bTrip THEN
        GVL.TripCause := 8;
    END_IF
    GVL.bTrip := TRUE;
    RETURN;
END_IF
// listing: x1 := (-0.5 * PosDrive1 * EXPT(10, -7) + Surgepos);
//          x2 := (0.5 * PosDrive1 * EXPT(10, -7) - Surgepos);
// x2 read PosDrive1, the left drive; thesis 6.2 'reads ... the actual drive position from
// both drives', so x2 reads PosDrive2. The 0.5 is the listing's: actual positions count
// 20 000 bit per mm (line 16), set points 1e-7 m per bit.
PosDrive1_m := 0.5 * DINT_TO_LREAL(GVL.PosDrive1) * EXPT(10, -7);
PosDrive2_m := 0.5 * DINT_TO_LREAL(GVL.PosDrive2) * EXPT(10, -7);
x1 := (-PosDrive1_m + GVL.Surgepos);
x2 := (PosDrive2_m - GVL.Surgepos);

IF bCalibrate THEN
    springOffset1 := VenstreKraftring / springstiff1 - x1;
    springOffset2 := HoyreKraftring / springstiff2 - x2;
    bCalibrate := FALSE;
END_IF

Fx1 := springstiff1 * (x1 + springOffset1);
Fx2 := springstiff2 * (x2 + springOffset2);

dF := Fx1 - Fx2;

SumForce := Fx2 - Fx1; //Check forces from each actuator
SumKraft := HoyreKraftring - VenstreKraftring;
// listing: scopeDiff := FromJava - dF, i.e. FromJava + SumForce. FromJava is the mooring's
// force on the floater along +x (D.2 sums MOP.ExternalForce), SumForce the springs' force on
// it: the error the drive corrects is their difference (as in dx below); the listing's
// monitor read twice the force while the rig tracked it. Monitor only.
scopeDiff := GVL.FromJava - SumForce;

startEdge(CLK := GVL.startRHTMT);
IF startEdge.Q THEN
    EnvDrivePos0 := PosDrive2_m;
END_IF
Fx2Base := Fx2 - springstiff2 * (PosDrive2_m - EnvDrivePos0);
// listing: SumForce (both springs) was driven to the FEM force, so the mooring drive
// cancelled the wave force of the environmental spring
SumMooring := Fx2Base - Fx1;

// carriage velocity from the encoder, low-passed over about 10 cycles
vSurge := 0.9 * vSurge + 0.1 * (GVL.Surgepos - surgePrev) / 0.001;
surgePrev := GVL.Surgepos;
FricFF := 0;
// Added (issue 17): the friction estimate (see bFrictionEst)
fbFricEst(fNetForce_N := REAL_TO_LREAL(HoyreKraftring) - REAL_TO_LREAL(VenstreKraftring),
          fSurge_m := GVL.Surgepos, bEnable := bFrictionEst, fInitial_N := FrictionComp,
          fMass_kg := CarriageMass_kg);
IF bFrictionEst THEN
    FrictionUsed := fbFricEst.fEstimate_N;
ELSE
    FrictionUsed := FrictionComp;
END_IF
IF bFrictionComp THEN
    IF vSurge > vDeadband THEN
        FricFF := FrictionUsed;
    ELSIF vSurge < -vDeadband THEN
        FricFF := -FrictionUsed;
    END_IF
END_IF
ForceTarget := GVL.FromJava + FricFF;
// Added (issue 17): the drive position at which the springs give ForceTarget, and the
// drive compensators' lead on it (see bDriveFF, bAdaptiveComp)
DriveDesired_m := GVL.Surgepos + springOffset1 - (Fx2Base - ForceTarget) / springstiff1;
fbDriveFF(fDesired_m := DriveDesired_m, bEnable := bDriveFF, fLag_s := DriveLag_s);
fbAdaptive(fCommand_m := GVL.motorpos1 * EXPT(10, -7), fMeasured_m := PosDrive1_m,
           fDesired_m := DriveDesired_m, bEnable := bAdaptiveComp AND GVL.runRHTMT,
           fDelay0_s := DriveLag_s);
DriveLead_m := GVL.rampfactor * (fbDriveFF.fLead_m + fbAdaptive.fLead_m);

// listing: dx := - (FromJava - SumForce) / springstiff. By lines 2-3 a larger PosDrive1
// shortens the left spring and raises SumForce, and FromJava is the force on the floater
// along +x (D.2): with the minus the drive moves away from the force asked, a positive
// feedback the rig that ran RTHMT stably (thesis 8.1.2) cannot have had. The sign follows
// lines 2-3. The ramp (rampfactor, 6.3) was computed but never used.
dx := GVL.rampfactor * (ForceTarget - SumMooring) / springstiff;
GVL.scopeDx := dx;

GVL.motorpos1 := (PosDrive1_m + dx + DriveLead_m) * EXPT(10, 7); // listing: PosDrive1 + dx
//diPosActualValue 1mm =20 000bit
motorpoScaled := LREAL_TO_DINT(GVL.motorpos1);
END_PROGRAM
