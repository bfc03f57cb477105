"""ReqIF XHTML <-> plain text: tools' XHTML renders readably; export -> import of any text
gives back its normal form, and the normal form is a fixed point."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from lxml import etree

from fgs_verify.interchange.xhtml import (
    bad_xml_character,
    normalize_text,
    text_to_xhtml,
    xhtml_to_text,
)

NS = 'xmlns:xhtml="http://www.w3.org/1999/xhtml" xmlns:reqif-xhtml="http://www.w3.org/1999/xhtml"'


def render(fragment: str) -> str:
    return xhtml_to_text(etree.fromstring(f"<THE-VALUE {NS}>{fragment}</THE-VALUE>"))


def test_nested_lists_render_as_indented_items():
    text = render("""<xhtml:div><xhtml:p>The FGS shall:</xhtml:p>
      <xhtml:ul>
        <xhtml:li>hold the LOS
          <xhtml:ol start="3"><xhtml:li>in x,</xhtml:li>
            <xhtml:li>in <xhtml:b>y</xhtml:b>;</xhtml:li></xhtml:ol>
        </xhtml:li>
        <xhtml:li>report &lt;status&gt; &amp; time</xhtml:li>
      </xhtml:ul></xhtml:div>""")
    assert text == ("The FGS shall:\n\n"
                    "- hold the LOS\n"
                    "  3. in x,\n"
                    "  4. in y;\n"
                    "- report <status> & time")


def test_tables_render_as_rows_with_a_header_rule():
    text = render("""<xhtml:table><xhtml:caption>Limits</xhtml:caption>
      <xhtml:thead><xhtml:tr><xhtml:th>Axis</xhtml:th><xhtml:th>Limit</xhtml:th></xhtml:tr></xhtml:thead>
      <xhtml:tbody><xhtml:tr><xhtml:td>x</xhtml:td><xhtml:td>30
         mas</xhtml:td></xhtml:tr><xhtml:tr><xhtml:td/><xhtml:td>K<xhtml:sub>p</xhtml:sub></xhtml:td></xhtml:tr></xhtml:tbody>
      </xhtml:table>""")
    assert text == "Limits\n| Axis | Limit |\n| --- | --- |\n| x | 30 mas |\n| | Kp |"


def test_breaks_comments_objects_links_and_prefixes():
    text = render("""<reqif-xhtml:div><!-- connector note -->
      <reqif-xhtml:span>Line one</reqif-xhtml:span><reqif-xhtml:br/>
      line   two <reqif-xhtml:object data="files\\fig 1.png" type="image/png"/>
      <reqif-xhtml:a href="https://example.org/b">the table</reqif-xhtml:a><?pi skip?>
      </reqif-xhtml:div>""")
    assert text == "Line one\nline two [image: fig 1.png] the table <https://example.org/b>"


def test_default_namespace_xhtml_and_pre_blocks():
    text = render('<div xmlns="http://www.w3.org/1999/xhtml"><p>a\n  b</p>'
                  '<pre>  code(x)\n    more  </pre><blockquote><p>quoted</p></blockquote></div>')
    assert text == "a b\n\n  code(x)\n    more\n\n> quoted"


def test_export_uses_p_for_plain_and_pre_for_indented_paragraphs():
    assert text_to_xhtml("a  b\nc\n\n  - x\n  - y") == (
        "<xhtml:div><xhtml:p>a b<xhtml:br/>c</xhtml:p>"
        "<xhtml:pre>  - x\n  - y</xhtml:pre></xhtml:div>")
    assert text_to_xhtml("x < y & z") == (
        "<xhtml:div><xhtml:p>x &lt; y &amp; z</xhtml:p></xhtml:div>")


#: XML-safe characters: letters (incl. CJK, Greek, emoji), digits, punctuation and XML
#: specials, NBSP, indentation, tabs and line breaks.
TEXT = st.text(alphabet=st.sampled_from(list("ab Z09-|.<>&\"'#:;*µ±°–—€ΩλΣ中文😀\u00a0\t\n\r ")),
               max_size=80)


@settings(max_examples=300, deadline=None)
@given(TEXT)
def test_export_then_import_gives_the_normal_form(text):
    xhtml = text_to_xhtml(text)
    assert bad_xml_character(xhtml) is None
    assert render(xhtml) == normalize_text(text)


@settings(max_examples=300, deadline=None)
@given(TEXT)
def test_normal_form_is_a_fixed_point(text):
    once = normalize_text(text)
    assert normalize_text(once) == once
    assert "\r" not in once and "\n\n\n" not in once and once == once.strip("\n")


def test_characters_xml_cannot_carry_are_found():
    assert bad_xml_character("ok \t\n text µ") is None
    assert bad_xml_character("bell \x07 here") == "\x07"
