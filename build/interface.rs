//! The shaders' interface, reflected from their SPIR-V (with spirq) and written as Rust
//! (`$OUT_DIR/shader_interface.rs`), so that no binding number, descriptor kind, block offset
//! or push-constant size is written by hand in Rust.
//!
//! A *program* is every shader with one file stem (`mesh.vert` and `mesh.frag` are `mesh`).
//! For each program the module `interface::<stem>` holds:
//! - `SetN<T>`: one field per binding of descriptor set N, named after the GLSL variable (or
//!   its block, for an anonymous instance), with `KINDS` and `into_array()` in binding order, so
//!   that a set written from it can neither miss a binding nor put one in the wrong place (a
//!   set whose bindings leave a gap gets `BINDINGS` only);
//! - `setN::NAME`: each binding's number;
//! - `PUSH_CONSTANT_SIZE`;
//! - each sized struct of its blocks as a `#[repr(C)]`, `Pod` struct of the same layout
//!   (std430 offsets and array strides as glslang assigns them), with size and offset
//!   assertions; each unsized block (a runtime array at its end) as a unit struct with
//!   `<MEMBER>_OFFSET` and `<MEMBER>_STRIDE`.
//!
//! Reflection reads unoptimised SPIR-V (the optimiser strips names and unused bindings), and
//! takes the union over a program's stages and variants; a binding or struct that differs
//! between them is a build error.

use rspirv::dr::{Instruction, Operand};
use rspirv::spirv::{Decoration, Op, StorageClass};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

// The registry's: `snake_case` names to `CamelCase` types.
use crate::camel_case;

/// What a binding holds, as `gpu::BindingKind` names it.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Binding {
    /// The Rust field name.
    name: String,
    /// The GLSL name shown in docs.
    glsl: String,
    kind: &'static str,
}

/// A struct member as Rust declares it.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Member {
    name: String,
    offset: usize,
    /// The Rust type; `None` for a runtime array (unsized).
    rust: Option<String>,
    /// Bytes (sized members) or the array stride (runtime arrays).
    size: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Struct {
    members: Vec<Member>,
    /// Its size as an array element (the stride), or its members' extent where it is never one.
    size: usize,
}

#[derive(Default)]
struct Program {
    sources: BTreeSet<String>,
    sets: BTreeMap<u32, BTreeMap<u32, Binding>>,
    push_constant_size: usize,
    structs: BTreeMap<String, Struct>,
}

/// Every program's interface, gathered shader by shader.
#[derive(Default)]
pub struct Interface {
    programs: BTreeMap<String, Program>,
}

fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 && !out.ends_with('_') {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// A SPIR-V type, as far as the interface needs it.
#[derive(Debug, Clone)]
enum Ty {
    Scalar(&'static str),
    Vector(u32, u32),
    /// Column type, columns.
    Matrix(u32, u32),
    /// Element, length's constant.
    Array(u32, u32),
    RuntimeArray(u32),
    Struct(Vec<u32>),
    Pointer(u32),
    /// Its `Sampled` operand: 1 sampled, 2 storage.
    Image(u32),
    SampledImage,
    Other,
}

/// One module's names, decorations, types and constants.
#[derive(Default)]
struct Module {
    names: HashMap<u32, String>,
    member_names: HashMap<(u32, u32), String>,
    decorations: HashMap<(u32, Decoration), u32>,
    member_decorations: HashMap<(u32, u32, Decoration), u32>,
    types: HashMap<u32, Ty>,
    constants: HashMap<u32, u32>,
    /// Global variables: id, type, storage class.
    variables: Vec<(u32, u32, StorageClass)>,
}

/// Collects every instruction.
struct Instructions(Vec<Instruction>);

impl rspirv::binary::Consumer for Instructions {
    fn initialize(&mut self) -> rspirv::binary::ParseAction {
        rspirv::binary::ParseAction::Continue
    }
    fn finalize(&mut self) -> rspirv::binary::ParseAction {
        rspirv::binary::ParseAction::Continue
    }
    fn consume_header(&mut self, _: rspirv::dr::ModuleHeader) -> rspirv::binary::ParseAction {
        rspirv::binary::ParseAction::Continue
    }
    fn consume_instruction(&mut self, i: Instruction) -> rspirv::binary::ParseAction {
        self.0.push(i);
        rspirv::binary::ParseAction::Continue
    }
}

fn literal(i: &Instruction, at: usize) -> u32 {
    match i.operands.get(at) {
        Some(Operand::LiteralBit32(v)) => *v,
        _ => 0,
    }
}

fn id(i: &Instruction, at: usize) -> u32 {
    match i.operands.get(at) {
        Some(Operand::IdRef(v)) => *v,
        _ => 0,
    }
}

impl Module {
    fn load(words: &[u32]) -> Result<Self, String> {
        // A flat list: rspirv's module loader refuses SPIR-V 1.6's OpExecutionModeId.
        let mut instructions = Instructions(Vec::new());
        rspirv::binary::parse_words(words, &mut instructions)
            .map_err(|e| format!("cannot parse SPIR-V: {e}"))?;
        let instructions = instructions.0;
        let mut m = Module::default();
        for i in &instructions {
            match (i.class.opcode, i.operands.as_slice()) {
                (Op::Name, [Operand::IdRef(target), Operand::LiteralString(name)]) => {
                    m.names.insert(*target, name.clone());
                }
                (
                    Op::MemberName,
                    [
                        Operand::IdRef(target),
                        Operand::LiteralBit32(member),
                        Operand::LiteralString(name),
                    ],
                ) => {
                    m.member_names.insert((*target, *member), name.clone());
                }
                _ => {}
            }
        }
        for i in &instructions {
            match (i.class.opcode, i.operands.as_slice()) {
                (Op::Decorate, [Operand::IdRef(target), Operand::Decoration(d), rest @ ..]) => {
                    let value = match rest.first() {
                        Some(Operand::LiteralBit32(v)) => *v,
                        _ => 1,
                    };
                    m.decorations.insert((*target, *d), value);
                }
                (
                    Op::MemberDecorate,
                    [
                        Operand::IdRef(target),
                        Operand::LiteralBit32(member),
                        Operand::Decoration(d),
                        rest @ ..,
                    ],
                ) => {
                    let value = match rest.first() {
                        Some(Operand::LiteralBit32(v)) => *v,
                        _ => 1,
                    };
                    m.member_decorations.insert((*target, *member, *d), value);
                }
                _ => {}
            }
        }
        let mut inside_function = false;
        for i in &instructions {
            match i.class.opcode {
                Op::Function => inside_function = true,
                Op::FunctionEnd => inside_function = false,
                _ => {}
            }
            let Some(result) = i.result_id else { continue };
            let ty = match i.class.opcode {
                Op::TypeFloat if literal(i, 0) == 32 => Ty::Scalar("f32"),
                Op::TypeInt if literal(i, 0) == 32 => {
                    Ty::Scalar(if literal(i, 1) == 1 { "i32" } else { "u32" })
                }
                Op::TypeVector => Ty::Vector(id(i, 0), literal(i, 1)),
                Op::TypeMatrix => Ty::Matrix(id(i, 0), literal(i, 1)),
                Op::TypeArray => Ty::Array(id(i, 0), id(i, 1)),
                Op::TypeRuntimeArray => Ty::RuntimeArray(id(i, 0)),
                Op::TypeStruct => Ty::Struct((0..i.operands.len()).map(|k| id(i, k)).collect()),
                Op::TypePointer => match i.operands.as_slice() {
                    [Operand::StorageClass(_), Operand::IdRef(pointee)] => Ty::Pointer(*pointee),
                    _ => Ty::Other,
                },
                Op::TypeImage => Ty::Image(literal(i, 5)),
                Op::TypeSampledImage => Ty::SampledImage,
                Op::Constant => {
                    m.constants.insert(result, literal(i, 0));
                    continue;
                }
                Op::Variable if !inside_function => {
                    if let (Some(ty), Some(Operand::StorageClass(class))) =
                        (i.result_type, i.operands.first())
                    {
                        m.variables.push((result, ty, *class));
                    }
                    continue;
                }
                _ => Ty::Other,
            };
            m.types.insert(result, ty);
        }
        Ok(m)
    }

    fn ty(&self, id: u32) -> &Ty {
        self.types.get(&id).unwrap_or(&Ty::Other)
    }

    fn name(&self, id: u32) -> String {
        self.names.get(&id).cloned().unwrap_or_default()
    }

    /// Bytes of a sized type (a struct: to its last member's end); `None` for unsized ones.
    fn size(&self, ty: u32, matrix_stride: Option<u32>) -> Option<usize> {
        match self.ty(ty) {
            Ty::Scalar(_) => Some(4),
            Ty::Vector(_, n) => Some(4 * *n as usize),
            Ty::Matrix(_, columns) => Some(matrix_stride? as usize * *columns as usize),
            Ty::Array(_, length) => {
                let stride = *self.decorations.get(&(ty, Decoration::ArrayStride))? as usize;
                Some(stride * *self.constants.get(length)? as usize)
            }
            Ty::Struct(members) => {
                let last = members.len().checked_sub(1)? as u32;
                let offset = *self.member_decorations.get(&(ty, last, Decoration::Offset))? as usize;
                let stride = self
                    .member_decorations
                    .get(&(ty, last, Decoration::MatrixStride))
                    .copied();
                Some(offset + self.size(members[last as usize], stride)?)
            }
            _ => None,
        }
    }
}

impl Interface {
    /// Adds one compiled (unoptimised) shader of `file_name` to its program.
    pub fn add(&mut self, file_name: &str, words: &[u32]) -> Result<(), String> {
        let stem = file_name.split('.').next().unwrap_or(file_name).to_string();
        let m = Module::load(words).map_err(|e| format!("glsl/{file_name}: {e}"))?;
        let program = self.programs.entry(stem).or_default();
        program.sources.insert(file_name.to_string());
        for &(var, pointer, class) in &m.variables {
            let Ty::Pointer(pointee) = *m.ty(pointer) else {
                continue;
            };
            match class {
                StorageClass::PushConstant => {
                    let size = m.size(pointee, None).unwrap_or(0);
                    program.push_constant_size = program.push_constant_size.max(size);
                    program_struct(program, &m, file_name, pointee)?;
                }
                StorageClass::UniformConstant | StorageClass::Uniform | StorageClass::StorageBuffer => {
                    let (Some(&set), Some(&number)) = (
                        m.decorations.get(&(var, Decoration::DescriptorSet)),
                        m.decorations.get(&(var, Decoration::Binding)),
                    ) else {
                        continue;
                    };
                    let kind = match (class, m.ty(pointee)) {
                        (_, Ty::SampledImage) => "SampledTexture",
                        (_, Ty::Image(2)) => "StorageImage",
                        (StorageClass::StorageBuffer, _) => "StorageBuffer",
                        (StorageClass::Uniform, _)
                            if m.decorations.contains_key(&(pointee, Decoration::BufferBlock)) =>
                        {
                            "StorageBuffer"
                        }
                        (StorageClass::Uniform, _) => "UniformBuffer",
                        (_, other) => {
                            return Err(format!(
                                "glsl/{file_name}: set {set} binding {number} is a {other:?}, \
                                 which gpu::BindingKind has no kind for (arrays of descriptors \
                                 are not supported)"
                            ));
                        }
                    };
                    let glsl = Some(m.name(var))
                        .filter(|n| !n.is_empty())
                        .unwrap_or_else(|| m.name(pointee));
                    if glsl.is_empty() {
                        return Err(format!(
                            "glsl/{file_name}: set {set} binding {number} has no name to reflect"
                        ));
                    }
                    if let Ty::Struct(_) = m.ty(pointee) {
                        program_struct(program, &m, file_name, pointee)?;
                    }
                    let binding = Binding {
                        name: snake_case(&glsl),
                        glsl,
                        kind,
                    };
                    let bindings = program.sets.entry(set).or_default();
                    match bindings.get(&number) {
                        Some(known) if *known != binding => {
                            return Err(format!(
                                "glsl/{file_name}: set {set} binding {number} is `{}` ({}) here but \
                                 `{}` ({}) in another shader of the program",
                                binding.glsl, binding.kind, known.glsl, known.kind
                            ));
                        }
                        _ => {
                            bindings.insert(number, binding);
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The generated Rust module.
    pub fn rust(&self) -> Result<String, String> {
        let mut out = String::from(
            "// Generated by build.rs (build/interface.rs) from the SPIR-V of glsl/. Do not edit.\n\n",
        );
        for (stem, program) in &self.programs {
            write_program(&mut out, stem, program)?;
        }
        Ok(out)
    }
}

/// Records the struct `ty` and every struct inside it in `program`.
fn program_struct(program: &mut Program, m: &Module, file_name: &str, ty: u32) -> Result<(), String> {
    let Ty::Struct(member_types) = m.ty(ty) else {
        return Ok(());
    };
    let name = m.name(ty);
    if name.is_empty() {
        return Err(format!("glsl/{file_name}: a block struct without a name"));
    }
    let mut members = Vec::new();
    for (k, &member_ty) in member_types.iter().enumerate() {
        let k = k as u32;
        let member_name = m
            .member_names
            .get(&(ty, k))
            .cloned()
            .filter(|n| !n.is_empty())
            .ok_or_else(|| format!("glsl/{file_name}: member {k} of `{name}` has no name"))?;
        let context = |e: String| format!("glsl/{file_name}: `{name}.{member_name}`: {e}");
        let offset = *m
            .member_decorations
            .get(&(ty, k, Decoration::Offset))
            .ok_or_else(|| context("no offset".into()))? as usize;
        let matrix_stride = m
            .member_decorations
            .get(&(ty, k, Decoration::MatrixStride))
            .copied();
        let (rust, size) = match m.ty(member_ty) {
            Ty::RuntimeArray(element) => {
                let element = *element;
                program_struct(program, m, file_name, element)?;
                let stride = *m
                    .decorations
                    .get(&(member_ty, Decoration::ArrayStride))
                    .ok_or_else(|| context("no array stride".into()))? as usize;
                record_stride(program, m, element, stride).map_err(context)?;
                (None, stride)
            }
            _ => {
                let rust = rust_type(program, m, file_name, member_ty, matrix_stride).map_err(context)?;
                let size = m
                    .size(member_ty, matrix_stride)
                    .ok_or_else(|| context("no size".into()))?;
                (Some(rust), size)
            }
        };
        members.push(Member {
            name: member_name,
            offset,
            rust,
            size,
        });
    }
    let extent = members
        .last()
        .map(|m| {
            if m.rust.is_some() {
                m.offset + m.size
            } else {
                m.offset
            }
        })
        .unwrap_or(0);
    match program.structs.get(&name) {
        Some(known) if known.members != members => Err(format!(
            "glsl/{file_name}: struct `{name}` is laid out differently in another shader of the program"
        )),
        Some(_) => Ok(()),
        None => {
            program.structs.insert(
                name,
                Struct {
                    members,
                    size: extent,
                },
            );
            Ok(())
        }
    }
}

/// An array of `ty` with `stride`: a struct's size becomes the stride (std430 rounds it up).
fn record_stride(program: &mut Program, m: &Module, ty: u32, stride: usize) -> Result<(), String> {
    if let Ty::Struct(_) = m.ty(ty) {
        let name = m.name(ty);
        if let Some(record) = program.structs.get_mut(&name) {
            if stride < record.size {
                return Err(format!(
                    "`{name}` is {} bytes but its array stride is {stride}",
                    record.size
                ));
            }
            record.size = stride;
        }
    }
    Ok(())
}

/// The Rust type of a sized member, std430 as glslang lays it out.
fn rust_type(
    program: &mut Program,
    m: &Module,
    file_name: &str,
    ty: u32,
    matrix_stride: Option<u32>,
) -> Result<String, String> {
    let scalar = |id: u32| match m.ty(id) {
        Ty::Scalar(s) => Ok(*s),
        other => Err(format!("{other:?} has no Rust type here (32-bit scalars only)")),
    };
    match m.ty(ty).clone() {
        Ty::Scalar(s) => Ok(s.to_string()),
        Ty::Vector(component, n) => Ok(format!("[{}; {n}]", scalar(component)?)),
        Ty::Matrix(column, columns) => {
            let Ty::Vector(component, rows) = *m.ty(column) else {
                return Err("a matrix of non-vectors".into());
            };
            let stride = matrix_stride.ok_or("a matrix without a stride")?;
            if stride % 4 != 0 || stride < rows * 4 {
                return Err(format!("a matrix column stride of {stride}"));
            }
            // A column is `rows` floats padded to the stride (a mat3's column is 16 bytes).
            Ok(format!("[[{}; {}]; {columns}]", scalar(component)?, stride / 4))
        }
        Ty::Array(element, length) => {
            let n = *m
                .constants
                .get(&length)
                .ok_or("an array whose length is not a constant")?;
            let stride = *m
                .decorations
                .get(&(ty, Decoration::ArrayStride))
                .ok_or("an array without a stride")? as usize;
            let rust = rust_type(program, m, file_name, element, None)?;
            record_stride(program, m, element, stride)?;
            if !matches!(m.ty(element), Ty::Struct(_)) && m.size(element, None) != Some(stride) {
                return Err(format!(
                    "an array with a stride of {stride} over smaller elements: use 4-component vectors"
                ));
            }
            Ok(format!("[{rust}; {n}]"))
        }
        Ty::Struct(_) => {
            program_struct(program, m, file_name, ty)?;
            Ok(camel_case(&m.name(ty)))
        }
        other => Err(format!("{other:?} has no Rust type here")),
    }
}

fn write_program(out: &mut String, stem: &str, program: &Program) -> Result<(), String> {
    let sources: Vec<String> = program.sources.iter().map(|s| format!("`glsl/{s}`")).collect();
    writeln!(
        out,
        "/// The interface of {}, reflected from their SPIR-V.",
        sources.join(", ")
    )
    .unwrap();
    writeln!(out, "pub mod {stem} {{").unwrap();
    writeln!(out, "    #![allow(dead_code, unused_imports, clippy::all)]").unwrap();
    writeln!(out, "    use crate::gpu::BindingKind;\n").unwrap();
    writeln!(out, "    /// Bytes of push constants the program's stages read.").unwrap();
    writeln!(
        out,
        "    pub const PUSH_CONSTANT_SIZE: u32 = {};\n",
        program.push_constant_size
    )
    .unwrap();
    for (set, bindings) in &program.sets {
        write_set(out, *set, bindings);
    }
    for (name, s) in &program.structs {
        write_struct(out, name, s)?;
    }
    writeln!(out, "}}\n").unwrap();
    Ok(())
}

fn write_set(out: &mut String, set: u32, bindings: &BTreeMap<u32, Binding>) {
    writeln!(out, "    /// Each binding's number in descriptor set {set}.").unwrap();
    writeln!(out, "    pub mod set{set} {{").unwrap();
    for (number, b) in bindings {
        writeln!(out, "        /// `{}`.", b.glsl).unwrap();
        writeln!(
            out,
            "        pub const {}: u32 = {number};",
            b.name.to_uppercase()
        )
        .unwrap();
    }
    writeln!(out, "    }}\n").unwrap();
    let list: Vec<String> = bindings
        .iter()
        .map(|(n, b)| format!("({n}, BindingKind::{})", b.kind))
        .collect();
    writeln!(
        out,
        "    /// Descriptor set {set}: each binding's number and kind."
    )
    .unwrap();
    writeln!(
        out,
        "    pub const SET{set}_BINDINGS: [(u32, BindingKind); {}] = [{}];\n",
        list.len(),
        list.join(", ")
    )
    .unwrap();
    let contiguous = bindings.keys().copied().eq(0..bindings.len() as u32);
    if !contiguous {
        return;
    }
    writeln!(
        out,
        "    /// Descriptor set {set}, one field per binding: what is written to each."
    )
    .unwrap();
    writeln!(out, "    #[derive(Debug, Clone, Copy)]").unwrap();
    writeln!(out, "    pub struct Set{set}<T> {{").unwrap();
    for (number, b) in bindings {
        writeln!(out, "        /// Binding {number}: `{}` ({}).", b.glsl, b.kind).unwrap();
        writeln!(out, "        pub {}: T,", b.name).unwrap();
    }
    writeln!(out, "    }}\n").unwrap();
    let kinds: Vec<String> = bindings
        .values()
        .map(|b| format!("BindingKind::{}", b.kind))
        .collect();
    let fields: Vec<String> = bindings.values().map(|b| format!("self.{}", b.name)).collect();
    writeln!(out, "    impl<T> Set{set}<T> {{").unwrap();
    writeln!(out, "        /// What each binding holds, in binding order.").unwrap();
    writeln!(
        out,
        "        pub const KINDS: [BindingKind; {}] = [{}];",
        kinds.len(),
        kinds.join(", ")
    )
    .unwrap();
    writeln!(out, "        /// The fields in binding order.").unwrap();
    writeln!(
        out,
        "        pub fn into_array(self) -> [T; {}] {{ [{}] }}",
        fields.len(),
        fields.join(", ")
    )
    .unwrap();
    writeln!(out, "    }}\n").unwrap();
}

fn write_struct(out: &mut String, name: &str, s: &Struct) -> Result<(), String> {
    let rust_name = camel_case(name);
    let sized = s.members.iter().all(|m| m.rust.is_some());
    if !sized {
        writeln!(
            out,
            "    /// `{name}` (std430), which ends in a runtime array: its members' offsets."
        )
        .unwrap();
        writeln!(out, "    pub struct {rust_name};\n").unwrap();
        writeln!(out, "    impl {rust_name} {{").unwrap();
        for m in &s.members {
            let upper = m.name.to_uppercase();
            writeln!(out, "        /// Where `{}` starts.", m.name).unwrap();
            writeln!(out, "        pub const {upper}_OFFSET: usize = {};", m.offset).unwrap();
            if m.rust.is_none() {
                writeln!(out, "        /// Bytes per element of `{}`.", m.name).unwrap();
                writeln!(out, "        pub const {upper}_STRIDE: usize = {};", m.size).unwrap();
            }
        }
        writeln!(out, "    }}\n").unwrap();
        let header: Vec<Member> = s.members.iter().filter(|m| m.rust.is_some()).cloned().collect();
        if !header.is_empty() {
            let end = s.members.last().map_or(0, |m| m.offset);
            let doc = format!("The members of `{name}` before its runtime array (std430): {end} bytes.");
            return write_sized(out, &format!("{rust_name}Header"), &doc, &header, end);
        }
        return Ok(());
    }
    let doc = format!("`{name}` (std430): {} bytes.", s.size);
    write_sized(out, &rust_name, &doc, &s.members, s.size)
}

/// A `Pod` struct of sized `members` and `size` bytes, with size and offset assertions.
fn write_sized(
    out: &mut String,
    rust_name: &str,
    doc: &str,
    members: &[Member],
    size: usize,
) -> Result<(), String> {
    // std430 may leave holes: explicit padding keeps the struct `Pod` with the GLSL offsets.
    let mut fields = Vec::new();
    let mut at = 0;
    let mut pad = 0;
    let mut padding = |fields: &mut Vec<String>, from: usize, to: usize| {
        if to > from {
            fields.push(format!(
                "        /// Padding std430 leaves at bytes {from}..{to}.\n        pub _pad{pad}: [u32; {}],",
                (to - from) / 4
            ));
            pad += 1;
        }
    };
    for m in members {
        if m.offset < at || m.offset % 4 != 0 {
            return Err(format!(
                "struct `{rust_name}`: member `{}` at offset {} overlaps",
                m.name, m.offset
            ));
        }
        padding(&mut fields, at, m.offset);
        fields.push(format!(
            "        /// `{}`, at byte {}.\n        pub {}: {},",
            m.name,
            m.offset,
            m.name,
            m.rust.as_deref().unwrap()
        ));
        at = m.offset + m.size;
    }
    padding(&mut fields, at, size);
    writeln!(out, "    /// {doc}").unwrap();
    writeln!(out, "    #[repr(C)]").unwrap();
    writeln!(
        out,
        "    #[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]"
    )
    .unwrap();
    writeln!(out, "    pub struct {rust_name} {{").unwrap();
    for f in fields {
        writeln!(out, "{f}").unwrap();
    }
    writeln!(out, "    }}\n").unwrap();
    writeln!(out, "    impl {rust_name} {{").unwrap();
    writeln!(
        out,
        "        /// Bytes of one, its array stride where it is an element."
    )
    .unwrap();
    writeln!(out, "        pub const SIZE: usize = {size};").unwrap();
    writeln!(out, "    }}\n").unwrap();
    writeln!(out, "    const _: () = {{").unwrap();
    writeln!(
        out,
        "        assert!(std::mem::size_of::<{rust_name}>() == {size});"
    )
    .unwrap();
    for m in members {
        writeln!(
            out,
            "        assert!(std::mem::offset_of!({rust_name}, {}) == {});",
            m.name, m.offset
        )
        .unwrap();
    }
    writeln!(out, "    }};\n").unwrap();
    Ok(())
}
