"""TwinCAT's reserved keywords are refused as names, with file:line:column (issue 35 item 1).
The lists are Beckhoff Infosys' (rthmt_mj/plc/keywords.py names the pages); the shipped ST
compiles with none of them (tests/test_plc_rig_programs.py compiles every package)."""
import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.keywords import IEC_RESERVED, IL_OPERATORS, KEYWORDS
from rthmt_mj.plc.runtime import PLC


def compile_text(tmp_path, text):
    path = tmp_path / "k.st"
    path.write_text(text)
    return PLC.from_files([path])


# Beckhoff's list names each of these (the probe set, and one of each kind: an IL
# operator, a data type, an operator, a standard function, a keyword of the export format)
@pytest.mark.parametrize("name", ["r", "s", "st", "ld", "eq", "add", "cal", "ret", "R", "Ld",
                                  "jmpcn", "xorn", "stn", "word", "sqrt", "sizeof", "indexof",
                                  "bitadr", "ltime"])
def test_a_keyword_is_refused_as_a_variable_with_its_column(tmp_path, name):
    with pytest.raises(PLCCompileError) as info:
        compile_text(tmp_path, f"PROGRAM T\nVAR\n    a, {name} : LREAL;\nEND_VAR\n"
                     "a := 1.0;\nEND_PROGRAM\n")
    err = info.value
    assert (err.line, err.column) == (3, 8), str(err)
    assert f"'{name}'" in err.message and "TwinCAT reserves" in err.message


@pytest.mark.parametrize("text, line, column", [
    ("FUNCTION_BLOCK ST\nVAR_INPUT x : INT; END_VAR\nEND_FUNCTION_BLOCK\n"
     "PROGRAM T\nEND_PROGRAM\n", 1, 16),
    ("TYPE R :\nSTRUCT\n    a : INT;\nEND_STRUCT\nEND_TYPE\nPROGRAM T\nEND_PROGRAM\n", 1, 6),
    ("TYPE P :\nSTRUCT\n    ld : INT;\nEND_STRUCT\nEND_TYPE\nPROGRAM T\nEND_PROGRAM\n", 3, 5),
    ("PROGRAM T\nVAR_INPUT\n    cal : BOOL;\nEND_VAR\nEND_PROGRAM\n", 3, 5),
    ("PROGRAM T\nVAR\n    x : INT;\nEND_VAR\nEND_PROGRAM\n"
     "FUNCTION_BLOCK F\nEND_FUNCTION_BLOCK\nMETHOD Ret : INT\nEND_METHOD\n", 8, 8),
])
def test_keywords_are_refused_for_pous_types_members_and_methods(tmp_path, text, line, column):
    with pytest.raises(PLCCompileError) as info:
        compile_text(tmp_path, text)
    assert (info.value.line, info.value.column) == (line, column), str(info.value)
    assert "TwinCAT reserves" in info.value.message


@pytest.mark.parametrize("name", ["mod", "end_program", "action"])
def test_keywords_of_the_grammar_are_a_syntax_error_at_the_name(tmp_path, name):
    with pytest.raises(PLCCompileError) as info:
        compile_text(tmp_path, f"PROGRAM T\nVAR\n    a, {name} : LREAL;\nEND_VAR\nEND_PROGRAM\n")
    assert (info.value.line, info.value.column) == (3, 8), str(info.value)


def test_names_that_only_contain_a_keyword_are_accepted(tmp_path):
    plc = compile_text(tmp_path, "PROGRAM T\nVAR\n    rr, sT1, fR, ldx, nAdd, bEq : INT;\n"
                       "END_VAR\nrr := 1;\nEND_PROGRAM\n")
    plc.scan()
    assert plc.read("T.rr") == 1


def test_an_iec_reserved_name_is_a_c0543_warning(tmp_path):
    """C0543 (Infosys): TwinCAT 3.1.4024 warns, 'an error will be issued in future versions'."""
    plc = compile_text(tmp_path, "PROGRAM T\nVAR\n    char : BYTE;\nEND_VAR\nEND_PROGRAM\n")
    ws = plc.project.compiler.warnings
    assert [w.code for w in ws] == ["C0543"] and (ws[0].line, ws[0].column) == (3, 5)


def test_the_lists_hold_what_infosys_lists():
    """A spot check against the pages (keywords.py): the IL operators are all in, C0543's
    names are not errors."""
    assert {"LD", "LDN", "ST", "STN", "S", "R", "CAL", "RET", "JMPCN"} <= IL_OPERATORS
    assert {"READ_ONLY", "PERSISTENT", "WSTRING", "LTIME", "END_FUNCTION_BLOCK"} <= KEYWORDS
    assert not IEC_RESERVED & (KEYWORDS | IL_OPERATORS)
