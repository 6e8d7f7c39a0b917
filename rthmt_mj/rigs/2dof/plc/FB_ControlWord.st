// AX5000 control word: bits 15 drive on, 14 enable, 13 reset/halt (thesis C.2-C.4); all off
// on a trip.
FUNCTION_BLOCK FB_ControlWord
VAR_INPUT
    bOn : BOOL;
END_VAR
VAR_OUTPUT
    wCtrl : UINT;
END_VAR
IF bOn AND NOT GVL.bTrip THEN
    wCtrl := 2#1110_0000_0000_0000;
ELSE
    wCtrl := 0;
END_IF
END_FUNCTION_BLOCK
