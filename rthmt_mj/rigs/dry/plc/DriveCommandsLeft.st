// Left drive: the mooring drive (thesis appendix C.2, C.3), completed and corrected.
PROGRAM DriveCommandsLeft
VAR
    //Drive 1
    // listing: wCtrlWord1 AT %Q* : UINT; now GVL.wCtrlWord1 (a trip of either drive clears it)
    diPosControlValue1 AT %Q* : DINT;
    wStatusWord1 AT %I* : UINT;
    diVelActualValue1 AT %I* : DINT;
    diCorrVelocity1 : DINT;
    diGotoPosition1 : DINT;
    diPosActualValue1 AT %I* : DINT;

    wCtrlValue1 : UINT;
    w1Bit13 : UINT := 2#0010_0000_0000_0000;
    w1Bit14 : UINT := 2#0100_0000_0000_0000;
    w1Bit15 : UINT := 2#1000_0000_0000_0000;
    bDrive2On1 : BOOL := FALSE; // Controlword bit 15
    bDrive2Enable1 : BOOL := FALSE; // Controlword bit 14
    bDrive2RstHalt1 : BOOL := FALSE; // Controlword bit 13

    //Emergency parameters
    // set points, 1e-7 m per bit (C.2); the twin writes them from drive.software_limit_left_m
    MaxlimitLeftDrive : LREAL := 4000000;
    MinlimitLeftDrive : LREAL := -4000000;
    // Added: the carriage's surge range +-0.4 m (thesis 5.2.3)
    SurgeLimit : LREAL := 0.4;

    //Sine Curve
    fVal : LREAL;
    temp : LREAL;
    fAmp : LREAL := 0;
    fPeriod : LREAL := 30;
    diTime : DINT;
    // listing: runRHTMT, startRHTMT and PosDrive1 were declared here, PosDrive1 also in the
    // GVL (C.8); they are global now (GVL), as is the control word wCtrlWord1
END_VAR
VAR_OUTPUT
    // Added: status word bit 3 (the drive follows its target position) for the concepts'
    // programs, which run after MAIN in the same cycle (a read of another program's VAR is
    // TwinCAT's static-analysis warning SA0102)
    bFollowing1 : BOOL;
END_VAR

//Drive1 commands left drive
GVL.PosDrive1 := diPosActualValue1;
bFollowing1 := wStatusWord1.3;

wCtrlValue1 := 0;
IF bDrive2RstHalt1 THEN
    wCtrlValue1 := w1Bit13;
END_IF
IF bDrive2Enable1 THEN
    wCtrlValue1 := wCtrlValue1 OR w1Bit14;
END_IF
IF bDrive2On1 THEN
    wCtrlValue1 := wCtrlValue1 OR w1Bit15;
END_IF
GVL.wCtrlWord1 := wCtrlValue1;

diTime := diTime + 1;
IF diTime > 1000000 THEN
    diTime := 0;
END_IF

// listing: SHR(diVelActualValue1, 12); TwinCAT documents SHR for bit strings only (SA0052 on a
// DINT): the bit pattern shifted as a DWORD, as the twin always did
diCorrVelocity1 := DWORD_TO_DINT(SHR(DINT_TO_DWORD(diVelActualValue1), 12));
// Modify velocity to 20 bits

fVal := fAmp * SIN(6.28 * 0.001 * DINT_TO_REAL(diTime) / fPeriod);

// Pos in mm, loop time is 1 ms
IF wStatusWord1.3 THEN //Bit 3 : Drive is following target pos
    IF GVL.runRHTMT THEN
        diGotoPosition1 := LREAL_TO_DINT(GVL.motorpos1); //RHTMT calc; listing: REAL_TO_DINT of an LREAL
    ELSE
        diGotoPosition1 := LREAL_TO_DINT(fVal + TestRunSine.fSinePos); //Test sine curve; listing: fVal only
    END_IF
    diPosControlValue1 := diGotoPosition1;
// Send Target position command
END_IF

//Emergency check Turn off position controll
IF GVL.startRHTMT THEN
    // listing: the set point was checked from startRHTMT on; it reaches the drive only once
    // runRHTMT is set (a pull-out with the carriage held asks for far set points unused)
    IF GVL.runRHTMT AND (GVL.motorpos1 > MaxlimitLeftDrive OR GVL.motorpos1 < MinlimitLeftDrive) THEN
        // listing: turned off this drive only; a breach now trips both (bTrip)
        IF NOT GVL.bTrip THEN
            GVL.TripCause := 1;
        END_IF
        GVL.bTrip := TRUE;
    END_IF
    // Added: the actual position and the carriage surge are watched too. The actual position
    // counts 20 000 bit per mm (C.6 line 16), the limits 1e-7 m per bit: hence the 0.5.
    IF 0.5 * DINT_TO_LREAL(GVL.PosDrive1) > MaxlimitLeftDrive
            OR 0.5 * DINT_TO_LREAL(GVL.PosDrive1) < MinlimitLeftDrive THEN
        IF NOT GVL.bTrip THEN
            GVL.TripCause := 3;
        END_IF
        GVL.bTrip := TRUE;
    END_IF
    IF ABS(GVL.Surgepos) > SurgeLimit THEN
        IF NOT GVL.bTrip THEN
            GVL.TripCause := 5;
        END_IF
        GVL.bTrip := TRUE;
    END_IF
END_IF
IF GVL.bTrip THEN
    bDrive2On1 := FALSE;
    bDrive2Enable1 := FALSE;
    bDrive2RstHalt1 := FALSE;
    GVL.wCtrlWord1 := 0; // off in this very cycle
END_IF
END_PROGRAM
