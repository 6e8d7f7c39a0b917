// Environmental drive set point (thesis appendix C.7), completed.
PROGRAM EnvironmentalForcing // listing: Enviromentalforcing
VAR
    fAmp : LREAL := 3000000;
    diTime : DINT;
    fPeriod : LREAL := 5;
    fVal : LREAL;
    TurnOnWaves : BOOL;
    // Added: a force series instead of the sine (bit), set by the twin each cycle
    bSeries : BOOL := FALSE;
    fSeriesPos : LREAL;
    wavesEdge : R_TRIG;
END_VAR

// Added: diTime restarts when the waves are turned on (appendix E: 'diTime should be set
// to zero ... else a sudden step response will occur')
wavesEdge(CLK := TurnOnWaves);
IF wavesEdge.Q THEN
    diTime := 0;
END_IF

IF TurnOnWaves = TRUE THEN
    diTime := diTime + 1;
    IF bSeries THEN
        fVal := fSeriesPos;
    ELSE
        fVal := fAmp * SIN(6.28 * 0.001 * DINT_TO_REAL(diTime) / fPeriod);
    END_IF
    // Pos in mm, loop time is 1 ms
ELSE
    fVal := 0; // Added: without waves the drive rests (the listing kept the last value)
END_IF
// listing: fVal reached no drive; it is the right drive's set point (counts)
motorpos2 := fVal;
END_PROGRAM
