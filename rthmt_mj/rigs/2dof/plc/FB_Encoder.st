// Carriage encoder to metres: the unwrap of ReadSurgePos (../st, thesis C.5).
FUNCTION_BLOCK FB_Encoder
VAR_INPUT
    Counts : UDINT;
END_VAR
VAR_OUTPUT
    Pos : LREAL; // m
END_VAR
VAR
    temp : LREAL;
END_VAR
temp := UDINT_TO_LREAL(Counts);
IF temp > EXPT(2, 32) - 1000000 THEN
    Pos := (EXPT(2, 32) - temp) * EXPT(10, -6);
ELSE
    Pos := -temp * EXPT(10, -6);
END_IF
END_FUNCTION_BLOCK
