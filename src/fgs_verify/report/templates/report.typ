// The PDF report. Every value comes from the report view, read as data (JSON from
// sys.inputs.report; each figure's SVG from sys.inputs."fig-KEY"): no user string is ever
// markup, so statements, ids and assumptions print verbatim whatever they hold.
#let d = json(bytes(sys.inputs.report))
#let doc = d.document

#let vcol = (pass: rgb("#1a7f37"), fail: rgb("#c62828"), inconclusive: rgb("#b26a00"),
  error: rgb("#6a1b9a"), not_run: rgb("#757575"), "none": rgb("#757575"),
  verified: rgb("#1a7f37"), failed: rgb("#c62828"), partial: rgb("#b26a00"),
  not_verified: rgb("#757575"), fresh: rgb("#1a7f37"), stale: rgb("#b26a00"),
  never_run: rgb("#757575"))
#let grey = luma(95)

#set document(title: doc.title + " " + doc.id + " rev. " + doc.revision,
  author: "fgs-verify " + d.version)
#set text(font: "Libertinus Serif", size: 9.5pt, lang: "en", fallback: true)
#set par(justify: false, leading: 0.55em, spacing: 0.8em)
#set heading(numbering: "1.1")
#show heading.where(level: 1): set text(size: 14pt)
#show heading.where(level: 2): set text(size: 12pt)
#show heading.where(level: 3): set text(size: 10.5pt)
#show heading: set block(above: 1.1em, below: 0.6em)
#show link: set text(fill: rgb("#0b5394"))
#set table(stroke: 0.4pt + luma(170), inset: (x: 3pt, y: 2.5pt))
#show table.cell.where(y: 0): set text(weight: "bold")
#show table: set text(size: 8pt)
#set figure(gap: 0.5em)
#show figure.caption: set text(size: 8pt, fill: grey)

#set page(paper: "a4", margin: (x: 1.7cm, top: 2.1cm, bottom: 2.0cm),
  header: context {
    if counter(page).get().first() > 1 {
      set text(size: 7.5pt, fill: grey)
      [#doc.id rev. #doc.revision #h(1fr) #doc.title]
      v(-0.6em)
      line(length: 100%, stroke: 0.3pt + luma(160))
    }
  },
  footer: context {
    set text(size: 7.5pt, fill: grey)
    [Run #d.run_id · results of #d.generated_at #h(1fr) #doc.id rev. #doc.revision · page
      #counter(page).display() of #counter(page).final().first()]
  })

#let mono(s) = text(font: "DejaVu Sans Mono", size: 0.85em, s)
#let badge(key, label) = box(fill: vcol.at(key, default: grey).lighten(88%),
  stroke: 0.5pt + vcol.at(key, default: grey), inset: (x: 2.5pt, y: 1.5pt), radius: 2pt,
  baseline: 1.5pt, text(size: 7pt, weight: "bold", fill: vcol.at(key, default: grey), label))
#let key-of(v) = if v == none { "none" } else { v }
#let vbadge(v) = badge(key-of(v), d.verdict_text.at(key-of(v), default: upper(key-of(v))))
#let sbadge(s) = badge(key-of(s), d.status_text.at(key-of(s), default: upper(key-of(s))))
#let note(body) = text(size: 8pt, fill: grey, body)
#let bullets(items) = if items.len() > 0 { list(tight: true, ..items) }
#let boxed(colour, body) = block(width: 100%, fill: colour.lighten(90%), stroke: (left: 2pt + colour),
  inset: 6pt, breakable: true, body)

// A figure is printed where it is first shown; a later place showing the same drawing (two
// cases with the same evidence, a scenario's time series under several cases) names it and
// its page instead (``first`` false, set by the view in the order printed here): Typst
// writes an SVG's paths into every page showing it, so a project whose cases share their
// figures (issue 25: 682 cases, 26 drawings) would print them hundreds of times.
#let fig(f) = {
  let here = label("fig-" + f.key)
  if not f.at("first", default: true) {
    block(text(size: 8pt, fill: grey)[#f.caption: the same drawing as #ref(here) (page
      #context counter(page).at(here).first()).])
  } else {
    let size = d.figure_sizes.at(f.key)
    [#figure(image(bytes(sys.inputs.at("fig-" + f.key)), format: "svg",
        width: calc.min(size.at(0), 6.8) * 1in),
      caption: f.caption) #here]
  }
}

// --- cover -----------------------------------------------------------------------------
#page(header: none)[
  #v(2.2cm)
  #text(size: 22pt, weight: "bold", doc.title)
  #v(0.2cm)
  #text(size: 12pt, fill: grey)[Requirements verification report]
  #v(1cm)
  #table(columns: (4.2cm, 1fr), stroke: 0.4pt + luma(170), inset: 5pt,
    [Document number], strong(doc.id),
    [Revision], strong(doc.revision),
    [Date], d.date,
    [Run], [#d.run_id (results of #d.generated_at)],
    [Produced by], [fgs-verify #d.version, git #d.git],
    [Options], d.options,
  )
  #v(0.6cm)
  #boxed(if d.all_verified { vcol.pass } else { vcol.fail }, strong(d.headline))
  #if d.stale.len() > 0 {
    boxed(vcol.stale)[*STALE:* these inputs changed since the run; re-run fgs-verify run:
      #bullets(d.stale)]
  }
  #v(1fr)
  #text(size: 11pt, weight: "bold")[Approval]
  #table(columns: (3cm, 1fr, 4.5cm, 2.6cm), inset: (x: 5pt, y: 9pt),
    table.header[Role][Name][Signature][Date],
    ..doc.approvers.map(a => (a.role, a.name, [], [])).flatten())
  #note[This document is generated from the results of the run named above; the same
    results give the same document. Verdicts are those of the run; nothing here is edited by
    hand.]
]

#outline(depth: 2, indent: 1.2em)

// --- summary ---------------------------------------------------------------------------
= Summary <summary>
#boxed(if d.all_verified { vcol.pass } else { vcol.fail }, strong(d.headline))

#grid(columns: (1fr, 1fr), gutter: 8pt,
  [*Requirements* \ #for (key, label, n) in d.requirement_counts [#n #sbadge(key) #h(4pt)]],
  [*Verification cases* \ #for (key, label, n) in d.case_counts [#n #vbadge(key) #h(4pt)]])

#table(columns: (auto, 1fr, auto, auto),
  table.header[Requirement][Title][Status][Cases],
  ..d.requirements.map(r => (
    link(label("req-" + r.id), mono(r.id)), r.title, sbadge(r.status),
    if r.cases.len() == 0 [none] else {
      r.cases.map(c => [#vbadge(c.verdict) #mono(c.id)#if c.role == "informative" [ (informative)]]).join(linebreak())
    })).flatten())

#if d.problems.len() > 0 {
  boxed(vcol.fail)[*Why requirements are not verified*
    #list(tight: true, ..d.problems.map(((rid, status, lines)) => [#mono(rid) #sbadge(status)
      #list(tight: true, ..lines)]))]
}
#{
  let n = d.consistency.map(c => c.conflicts.len()).sum(default: 0)
  if n > 0 {
    boxed(vcol.fail)[*Requirement consistency: #n requirement pair(s) cannot both hold* on
      the model's optics; see @consistency.]
  }
}
#note[Informative cases (another reading of an ambiguous requirement) are run and shown but
  do not decide a requirement's status.]
#if d.margin_figure != none { fig(d.margin_figure) }

// --- design guidance -------------------------------------------------------------------
= Design guidance <guidance>
#if d.guidance.len() == 0 [
  No trade study is defined for this project (`trades/*.yaml`).
] else [
  #block(sticky: true)[The latest answer of each trade study (fgs-verify trade run NAME) and
    robust case (fgs-verify run --robust) and whether it still holds: _fresh_ (its spec,
    case, model and requirements are unchanged since it ran), _stale_ (one of them changed:
    not current evidence) or _never run_.]

  #table(columns: (auto, auto, 1fr),
    table.header[Study][Freshness][Answer],
    ..d.guidance.map(g => (
      [#mono(g.name) \ #note(g.title)],
      badge(g.freshness.replace(" ", "_"), upper(g.freshness)),
      [#if g.answer != "" [#g.answer \ ]#note(g.note)])).flatten())
]

// --- traceability matrix ---------------------------------------------------------------
= Traceability matrix <matrix>
#{
  show table: set text(size: 7.2pt)
  table(columns: (auto, auto, 1fr, auto, auto, auto, auto, auto, auto, auto),
    inset: (x: 2.5pt, y: 2pt),
    table.header[Requirement][Status][Criterion][Case][Role][Verdict][Value][Threshold][Margin][Margin~%],
    ..d.matrix.map(m => (mono(m.requirement), sbadge(m.requirement_status), m.criterion,
      mono(m.case), m.role, vbadge(m.verdict), m.value, m.threshold, m.margin,
      m.margin_pct)).flatten())
}
#note[Margin is signed (positive: the criterion is met with room to spare), in the metric's
  unit (the value's unit) and in % of the threshold.]

// --- requirement consistency -----------------------------------------------------------
#if d.consistency.len() > 0 [
  = Requirement consistency: jitter budget <consistency>
  For each GB-OTA-050 band: the diffraction-only PSF FWHM, the largest per-axis LOS jitter
  (RMS) for which the FWHM limit still holds, the FWHM at the LOS stability allocation, and
  the same for the Strehl limit under the reading of GB-OTA-060 that includes jitter. All
  angles in arcsec.
  #for c in d.consistency [
    *Model #c.model* · allocation #c.allocation

    #if c.error != "" [*Budget not computed:* #c.error]
    #if c.rows.len() > 0 {
      table(columns: 7,
        table.header[Band (nm)][FWHM limit][FWHM, diffraction only][Max jitter for FWHM][FWHM at allocation][Max jitter for Strehl][Strehl at allocation],
        ..c.rows.flatten())
    }
    #if c.conflicts.len() > 0 [*Conflicts (#c.conflicts.len()):* #list(tight: true, ..c.conflicts)] else [No conflict between the requirements on this model.]
  ]
]

// --- model assumptions -----------------------------------------------------------------
#if d.models.len() > 0 [
  = Model assumptions <assumptions>
  Where the paper is ambiguous or inconsistent, each reading is a named setting of the model
  file; the verdicts rest on the values in force here. Values the paper does not give are
  Phase-A assumptions.
  #for m in d.models [
    == Model #m.name (#mono(m.file))
    #table(columns: (auto, auto, 1fr, 1.4fr),
      table.header[Setting][In force][Readings][Ambiguity in the paper],
      ..m.choices.map(((s, v, a, i)) => (mono(s), v, a, i)).flatten())
    #if m.assumptions.len() > 0 {
      table(columns: (auto, 1fr, 1fr),
        table.header[Assumption][Value][Source],
        ..m.assumptions.map(((i, t, s)) => (mono(i), t, s)).flatten())
    }
    #bullets(m.warnings.map(w => [warning: #w]))
  ]
]

// --- evidence per requirement ----------------------------------------------------------
#let case-block(r, c) = {
  let informative = if c.role == "informative" [ #note[informative: reported, not rolled up]]
  [#heading(level: 3)[#c.id: #c.title #vbadge(c.verdict)#informative] #label(c.anchor)]
  if c.full_at != "" {
    par[This case also checks #mono(r.id); its evidence (scenario, assumptions, figures) is
      shown once, under #link(label(c.full_at), mono(c.full_under)) (page
      #context counter(page).at(label(c.full_at)).first()). *Measured:* #c.value · #c.runs]
    bullets(c.checks)
    return
  }
  if c.description != "" { par(c.description) }
  if c.reason != "" { par[*Why:* #c.reason] }
  par[*Measured:* #c.value · #c.runs]
  bullets(c.checks)
  if c.statistics.len() > 0 {
    [*Confidence-bounded verdict* (one-sided Clopper–Pearson; the run is the independent unit)]
    table(columns: 8,
      table.header[Criterion][Interpretation][Units meeting the bound][Estimate][Bounds on the fraction][Required][Runs to decide][Verdict],
      ..c.statistics.map(s => (s.criterion, s.interpretation, s.units, s.estimate, s.interval,
        s.requirement, s.runs_needed, vbadge(s.verdict))).flatten())
  }
  if c.cross_check.len() > 0 {
    boxed(if c.cross_check_warning { vcol.fail } else { luma(150) })[*Frequency-domain
      cross-check#if c.cross_check_warning [ — WARNING]:* #list(tight: true, ..c.cross_check)]
  }
  par[*Scenario:* #c.scenario.join(" · ")]
  [*Assumptions the verdict rests on* ]
  if c.assumptions.len() > 0 { list(tight: true, ..c.assumptions) } else { note[none stated] }
  for f in c.figures.filter(f => f.at("first", default: true)) { fig(f) }
  let again = c.figures.filter(f => not f.at("first", default: true))
  if again.len() > 0 {
    block(note[The same drawings as shown earlier: #again.map(f => [#f.caption.split(": ").slice(1).join(": ")
      (#ref(label("fig-" + f.key)), page #context counter(page).at(label("fig-" + f.key)).first())]).join("; ").])
  }
  note[Case file: #mono(c.file)]
}

= Evidence per requirement <evidence>
#for r in d.requirements [
  #heading(level: 2)[#r.id — #r.title #sbadge(r.status)] #label("req-" + r.id)
  #emph(r.statement)
  // a line, not a table: a table per requirement cost Typst ~0.5 MB each (issue 25)
  #par[*Method:* #r.method · *Spec status:* #r.spec_status · *Tags:* #r.tags · *Parents:*
    #r.parents.join("; ")#if r.source != "" [ · *Source:* #r.source] · *File:* #mono(r.file)]
  #if r.rationale != "" [*Rationale.* #r.rationale]
  #if r.notes != "" [*Notes.* #r.notes]
  #table(columns: (auto, 1fr, auto, auto),
    table.header[Criterion][Check][Status][Cases],
    ..r.criteria.map(c => (c.id, [#c.text#if c.description != "" [ \ #note(c.description)]],
      sbadge(c.status), c.cases)).flatten())
  #for c in r.cases { case-block(r, c) }
]

// --- trade studies ---------------------------------------------------------------------
#if d.trades.len() > 0 [
  = Trade studies <trades>
  #note[Design-space studies (fgs-verify trade run NAME): each point's verdict with its
    confidence, the boundary of the feasible region and the global sensitivities. A study
    whose trade spec, base case, model or requirements changed since it ran is labelled
    STALE and is not current evidence.]
  #for t in d.trades [
    == #t.title (#mono(t.name))#if t.stale [ #badge("stale", "STALE")]#if t.quick_look [ #note[quick look (--points/--runs)]]
    #if t.stale { boxed(vcol.stale)[Stale: re-run fgs-verify trade run #t.name: #list(tight: true, ..t.stale_reasons)] }
    *Answer:* #t.answer

    #note(t.summary)
    #for (key, caption) in t.figures { fig((key: key, caption: caption)) }
  ]
]

// --- robust verdicts (issue 22) ----------------------------------------------------------
#if d.robust.len() > 0 [
  = Robust verdicts <robust>
  #note[Robust cases (fgs-verify run --robust): the verdict over the model's stated
    uncertainties (a design of parameter samples x fresh seeds), the worst case a bounded
    search found, and the Sobol indices that say which assumptions decide it. A plain run
    does not run them: it shows their last result, fresh, STALE (not current evidence) or
    never run.]
  #for r in d.robust [
    == #r.title (#mono(r.name)) #vbadge(r.verdict) #note(r.freshness)
    #if r.freshness == "stale" { boxed(vcol.stale)[Stale: re-run #mono(r.rerun): #list(tight: true, ..r.stale_reasons)] }
    #if r.deciding != "" [*What decides it:* #r.deciding]

    #for line in r.lines [#note(line) \ ]
    #if r.worst.len() > 0 {
      table(columns: (auto, auto, auto), table.header[Worst case: parameter][Value][Nominal],
        ..r.worst.map(w => (mono(w.at(0)), w.at(1), w.at(2))).flatten())
    }
    #if r.freshness == "never run" [#note(r.answer)]
    #for (key, caption) in r.figures { fig((key: key, caption: caption)) }
  ]
]

// --- credibility (issue 21) --------------------------------------------------------------
#if d.credibility.len() > 0 [
  = Credibility of the verdicts <credibility>
  Per requirement: the model its verdict rests on and the pedigree of the parameters its
  result depends on, the validation cases covering that model, and a NASA-STD-7009A-style
  score (0–4) per factor, computed by #mono("fgs_verify.credibility"). Use history, M&S
  management and people qualifications are statements by people and are not assessed.
  #{
    show table: set text(size: 7pt)
    let labels = d.credibility.at(0).scores.map(s => s.at(0))
    table(columns: (auto, auto, 1fr, 1fr, ..labels.map(_ => auto)),
      inset: (x: 2.5pt, y: 2pt),
      table.header(..([Requirement], [Status], [Model (parameter pedigree)], [Validation]),
                   ..labels.map(l => [#l])),
      ..d.credibility.map(r => (mono(r.requirement), r.status, r.models,
        [#r.validation#if r.note != "" [ \ *#r.note*]],
        ..r.scores.map(s => s.at(1)))).flatten())
  }
]

// --- provenance ------------------------------------------------------------------------
= Scenarios and provenance <provenance>
#table(columns: (auto, 1fr, auto),
  table.header[Scenario][Description][Runs],
  ..d.scenarios.flatten())
#if d.objectives.len() > 0 [
  *Science objectives*
  #table(columns: (auto, auto, 1fr),
    table.header[Id][Objective][Statement],
    ..d.objectives.flatten())
]
#if d.render_notes.len() > 0 [
  *Notes of the renderers* #note[(warnings of third-party renderers on this machine; they do
    not change any verdict)]
  #list(tight: true, ..d.render_notes.map(mono))
]
*Input files (sha256)*
#table(columns: (1fr, auto),
  table.header[File][sha256 (first 12)],
  ..d.files.map(((p, s)) => (mono(p), mono(s))).flatten())
