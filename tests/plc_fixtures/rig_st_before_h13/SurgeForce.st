// Mooring drive set point from the FEM force (thesis appendix C.6), completed and corrected.
PROGRAM SurgeForce
VAR
//[m]
Force, x1, x2, Fx1, Fx2, SumForce, temp, dx, SumKraft, dF, scopeDiff,
motorpoScaled : LREAL;
springstiff : LREAL := 95.8;
springstiff1 : LREAL := 60.9; // listing: 60 (nominal); 60.9 N/m measured (thesis 6)
springstiff2 : LREAL := 60.9; // listing: 60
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
EnvDrivePos0 : LREAL;
Fx2Base, SumMooring : LREAL;
startEdge : R_TRIG;
// Added: friction compensation, a feed-forward of the carriage's measured Coulomb friction
// (thesis 8.1 and 9 ask for a damping model); the springs pull along the motion by it
bFrictionComp : BOOL := FALSE;
FrictionComp : LREAL := 3.40; // N, kinetic friction at 15 kg (thesis table 8.1)
vDeadband : LREAL := 0.005; // m/s: below this the carriage counts as still
vSurge, surgePrev, FricFF, ForceTarget : LREAL;
END_VAR

//Force and spring calculations
// Added: DriveCommandsRight runs after this program in MAIN, so the right drive's position
// is taken from its process image here, not from last cycle's PosDrive2
PosDrive2 := DriveCommandsRight.diPosActualValue2;
// listing: x1 := (-0.5 * PosDrive1 * EXPT(10, -7) + Surgepos);
//          x2 := (0.5 * PosDrive1 * EXPT(10, -7) - Surgepos);
// both from PosDrive1, and with a factor 0.5 that the 1e-7 m per bit of the drives
// (C.2 limits, 8.0.1 step) does not have
x1 := Surgepos - DINT_TO_LREAL(PosDrive1) * EXPT(10, -7);
x2 := DINT_TO_LREAL(PosDrive2) * EXPT(10, -7) - Surgepos;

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
scopeDiff := FromJava - SumForce;

startEdge(CLK := startRHTMT);
IF startEdge.Q THEN
    EnvDrivePos0 := DINT_TO_LREAL(PosDrive2) * EXPT(10, -7);
END_IF
Fx2Base := Fx2 - springstiff2 * (DINT_TO_LREAL(PosDrive2) * EXPT(10, -7) - EnvDrivePos0);
// listing: SumForce (both springs) was driven to the FEM force, so the mooring drive
// cancelled the wave force of the environmental spring
SumMooring := Fx2Base - Fx1;

// carriage velocity from the encoder, low-passed over about 10 cycles
vSurge := 0.9 * vSurge + 0.1 * (Surgepos - surgePrev) / 0.001;
surgePrev := Surgepos;
FricFF := 0;
IF bFrictionComp THEN
    IF vSurge > vDeadband THEN
        FricFF := FrictionComp;
    ELSIF vSurge < -vDeadband THEN
        FricFF := -FrictionComp;
    END_IF
END_IF
ForceTarget := FromJava + FricFF;

// listing: dx := - (FromJava - SumForce) / springstiff; the twin's drives count towards +x
// (the right drive), where a larger PosDrive1 shortens the left spring and raises SumForce;
// the ramp (rampfactor, 6.3) was computed but never used
dx := rampfactor * (ForceTarget - SumMooring) / springstiff;
scopeDx := dx;

motorpos1 := (DINT_TO_LREAL(PosDrive1) * EXPT(10, -7) + dx) * EXPT(10, 7);
//diPosActualValue 1mm =20 000bit   (listing comment; the code's 1e-7 m per bit holds)
motorpoScaled := LREAL_TO_DINT(motorpos1);
END_PROGRAM
