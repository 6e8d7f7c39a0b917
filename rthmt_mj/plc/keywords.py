"""The names TwinCAT 3 refuses as identifiers (of variables, POUs, types, global lists, members,
methods and properties), so that ST the twin accepts also builds in XAE.

Sources (each list as its page gives it):
    KEYWORDS      Beckhoff Infosys, TwinCAT 3 PLC, "Keywords" (tc3_plc_intro/2529971595):
                  "Keywords cannot be used as variable names", the listed keywords; and the
                  same page's keywords of the export format (ACTION, END_ACTION,
                  END_FUNCTION, END_FUNCTION_BLOCK, END_PROGRAM).
    IL_OPERATORS  IEC 61131-3 (2nd ed.) table 52, the IL operators TwinCAT also lists there
                  (LD, ST, S, R, CAL, RET, JMP and their C/N forms): an error in TwinCAT.
    IEC_RESERVED  Beckhoff Infosys, "Compiler Error C0543" (tc3_plc_intro/21271726475): names
                  reserved by IEC 61131-3 that TwinCAT 3.1.4024 accepts with a warning
                  ("An error will be issued in future versions"): the twin warns (C0543),
                  --strict refuses them.
    IEC_STRUCTURE IEC 61131-3 keywords of the POU and declaration structure that the Infosys
                  sample omits but that TwinCAT's parser reads as keywords (END_METHOD,
                  PROPERTY, EXTENDS, ...): a name spelled so cannot be declared in XAE.
"""
from __future__ import annotations

KEYWORDS = frozenset("""
ABS ACOS ADD ADR AND ANDN ARRAY ASIN AT ATAN
BITADR BOOL BY BYTE
CAL CALC CALCN CASE CONSTANT COS
DATE DINT DIV DO DT DWORD
ELSE ELSIF END_CASE END_FOR END_IF END_REPEAT END_STRUCT END_TYPE END_VAR END_WHILE EQ EXIT
EXP EXPT
FALSE FOR FUNCTION FUNCTION_BLOCK
GE GT
IF INDEXOF INT
JMP JMPC JMPCN
LD LDN LE LINT LN LOG LREAL LT LTIME LWORD
MAX METHOD MIN MOD MOVE MUL MUX
NE NOT
OF OR ORN
PARAMS PERSISTENT POINTER PROGRAM
R READ_ONLY READ_WRITE REAL REFERENCE REPEAT RET RETAIN RETC RETCN RETURN ROL ROR
S SEL SHL SHR SIN SINT SIZEOF SUPER SQRT ST STN STRING STRUCT SUB
TAN THEN THIS TIME TO TOD TRUE TRUNC TYPE
UDINT UINT ULINT UNTIL USINT
VAR VAR_CONFIG VAR_EXTERNAL VAR_GLOBAL VAR_IN_OUT VAR_INPUT VAR_OUTPUT VAR_STAT VAR_TEMP
WHILE WORD WSTRING
XOR XORN
ACTION END_ACTION END_FUNCTION END_FUNCTION_BLOCK END_PROGRAM
""".split())

IL_OPERATORS = frozenset("""
LD LDN ST STN S R AND ANDN OR ORN XOR XORN NOT ADD SUB MUL DIV MOD GT GE EQ NE LE LT
JMP JMPC JMPCN CAL CALC CALCN RET RETC RETCN
""".split())

IEC_STRUCTURE = frozenset("""
END_METHOD PROPERTY END_PROPERTY INTERFACE END_INTERFACE EXTENDS IMPLEMENTS ABSTRACT FINAL
VAR_ACCESS TIME_OF_DAY DATE_AND_TIME
""".split())

IEC_RESERVED = frozenset("""
CHAR WCHAR ANY_DERIVED ANY_ELEMENTARY ANY_MAGNITUDE ANY_SIGNED ANY_DURATION ANY_CHARS
ANY_CHAR CHAR_TO TO_CHAR WCHAR_TO TO_WCHAR ATAN2 USING CLASS
""".split())

RESERVED = KEYWORDS | IL_OPERATORS | IEC_STRUCTURE


def keyword_error(name: str, what: str = "a name") -> str | None:
    """Why TwinCAT refuses ``name`` as an identifier (None: accepted; case-insensitive, as
    TwinCAT's identifiers are)."""
    up = str(name).upper()
    if up in IL_OPERATORS:
        return (f"'{name}' is an IL operator keyword, which TwinCAT reserves: it cannot be "
                f"{what} (rename it)")
    if up in RESERVED:
        return f"'{name}' is a keyword TwinCAT reserves: it cannot be {what} (rename it)"
    return None


def keyword_warning(name: str) -> str | None:
    """TwinCAT's C0543 warning for a name reserved by IEC 61131-3 (None: none)."""
    if str(name).upper() in IEC_RESERVED:
        return (f"C0543: the name '{name}' is a reserved keyword in the IEC 61131-3 standard "
                "(TwinCAT: an error in future versions)")
    return None
