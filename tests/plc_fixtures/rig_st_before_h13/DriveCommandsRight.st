// Right drive: the environmental drive (thesis appendix C.4), completed and corrected.
PROGRAM DriveCommandsRight
VAR
    //Drive 1
    wCtrlWord2 AT %Q* : UINT;
    diPosControlValue2 AT %Q* : DINT;
    wStatusWord2 AT %I* : UINT;
    diVelActualValue2 AT %I* : DINT;
    diGotoPosition2, diCorrVelocity2 : DINT;
    diPosActualValue2 AT %I* : DINT;

    wCtrlValue2 : UINT;
    w2Bit13 : UINT := 2#0010_0000_0000_0000;
    w2Bit14 : UINT := 2#0100_0000_0000_0000;
    w2Bit15 : UINT := 2#1000_0000_0000_0000;
    bDrive2On2 : BOOL := FALSE; // Controlword bit 15
    bDrive2Enable2 : BOOL := FALSE; // Controlword bit 14
    bDrive2RstHalt2 : BOOL := FALSE; // Controlword bit 13

    //Emergency parameters
    MaxlimitRightDrive : LREAL := 3500000;
    MinlimitRightDrive : LREAL := - 3500000;
END_VAR

//Drive1 commands left drive
// Added: the listing never read the right drive's position (SurgeForce needs it)
PosDrive2 := diPosActualValue2;

wCtrlValue2 := 0;
IF bDrive2RstHalt2 THEN
    wCtrlValue2 := w2Bit13;
END_IF
IF bDrive2Enable2 THEN
    wCtrlValue2 := wCtrlValue2 OR w2Bit14;
END_IF
IF bDrive2On2 THEN
    wCtrlValue2 := wCtrlValue2 OR w2Bit15;
END_IF
wCtrlWord2 := wCtrlValue2;

IF wStatusWord2.3 THEN //Bit 3 : Drive is following target pos
    diGotoPosition2 := LREAL_TO_DINT(motorpos2); // listing: REAL_TO_DINT of an LREAL
    diPosControlValue2 := diGotoPosition2;
// Send Target position command
END_IF
diCorrVelocity2 := SHR(diVelActualValue2, 12);
// Modify velocity to 20 bits

//Emergency check Turn off position controll
IF motorpos2 > MaxlimitRightDrive OR motorpos2 < MinlimitRightDrive THEN
    // listing: turned off this drive only; a breach now trips both (bTrip)
    IF NOT bTrip THEN
        TripCause := 2;
    END_IF
    bTrip := TRUE;
END_IF
IF startRHTMT AND (DINT_TO_LREAL(PosDrive2) > MaxlimitRightDrive OR DINT_TO_LREAL(PosDrive2) < MinlimitRightDrive) THEN
    IF NOT bTrip THEN
        TripCause := 4;
    END_IF
    bTrip := TRUE;
END_IF
IF bTrip THEN
    bDrive2On2 := FALSE; // Controlword bit 15
    bDrive2Enable2 := FALSE; // Controlword bit 14
    bDrive2RstHalt2 := FALSE; // Controlword bit 13
    wCtrlWord2 := 0;
    // the left drive ran earlier in this cycle: switch it off here as well
    DriveCommandsLeft.wCtrlWord1 := 0;
    DriveCommandsLeft.bDrive2On1 := FALSE;
    DriveCommandsLeft.bDrive2Enable1 := FALSE;
    DriveCommandsLeft.bDrive2RstHalt1 := FALSE;
END_IF
END_PROGRAM
