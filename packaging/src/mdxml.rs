//! Just enough reading of an unzipped `modelDescription.xml` to act as an importer: the root's
//! attributes and each `<ScalarVariable>`'s name, value reference and type element.

/// Decodes the five predefined XML entities and numeric character references.
fn unescape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        o.push_str(&rest[..i]);
        let tail = &rest[i..];
        let Some(semi) = tail.find(';') else {
            o.push_str(tail);
            return o;
        };
        let ent = &tail[1..semi];
        let decoded = match ent {
            "amp" => Some('&'),
            "lt" => Some('<'),
            "gt" => Some('>'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            _ => ent
                .strip_prefix("#x")
                .and_then(|h| u32::from_str_radix(h, 16).ok())
                .or_else(|| ent.strip_prefix('#').and_then(|d| d.parse().ok()))
                .and_then(char::from_u32),
        };
        match decoded {
            Some(c) => o.push(c),
            None => o.push_str(&tail[..=semi]),
        }
        rest = &tail[semi + 1..];
    }
    o.push_str(rest);
    o
}

/// The attributes of the start tag beginning at `tag` (text after `<name`), up to `>`.
fn attributes(tag: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = tag;
    loop {
        rest = rest.trim_start();
        if rest.is_empty() || rest.starts_with('>') || rest.starts_with("/>") {
            break;
        }
        let Some(eq) = rest.find('=') else { break };
        let key = rest[..eq].trim().to_string();
        let after = rest[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(end) = after[1..].find(q) else { break };
        out.push((key, unescape(&after[1..1 + end])));
        rest = &after[end + 2..];
    }
    out
}

/// The start tags named `name` (`<name ...>`), each as its attribute list, in document order.
fn elements(xml: &str, name: &str) -> Vec<(usize, Vec<(String, String)>)> {
    let open = format!("<{name}");
    xml.match_indices(open.as_str())
        .filter_map(|(i, _)| {
            let after = &xml[i + open.len()..];
            let next = after.chars().next()?;
            if !(next.is_whitespace() || next == '>' || next == '/') {
                return None;
            }
            let end = after.find('>')?;
            Some((i, attributes(&after[..end])))
        })
        .collect()
}

/// The value of attribute `attr` of the first element named `element`.
pub fn first_attr(xml: &str, element: &str, attr: &str) -> Option<String> {
    let (_, attrs) = elements(xml, element).into_iter().next()?;
    attrs.into_iter().find(|(k, _)| k == attr).map(|(_, v)| v)
}

/// One `<ScalarVariable>` as an importer sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XmlVariable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// Type element: Real, Integer, Boolean, String or Enumeration.
    pub type_element: String,
}

/// Every `<ScalarVariable>` of the model description, in order.
pub fn scalar_variables(xml: &str) -> Result<Vec<XmlVariable>, String> {
    let mut out = Vec::new();
    for (pos, attrs) in elements(xml, "ScalarVariable") {
        let get = |k: &str| attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
        let name =
            get("name").ok_or_else(|| format!("ScalarVariable at byte {pos} has no name"))?;
        let vr = get("valueReference")
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("ScalarVariable {name:?} has no valid valueReference"))?;
        let body = &xml[pos..];
        let type_element = ["Real", "Integer", "Boolean", "String", "Enumeration"]
            .iter()
            .filter_map(|t| body.find(&format!("<{t}")).map(|i| (i, *t)))
            .min()
            .map(|(_, t)| t.to_string())
            .ok_or_else(|| format!("ScalarVariable {name:?} has no type element"))?;
        out.push(XmlVariable {
            name,
            vr,
            type_element,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M &amp; N" guid="{abc}">
<ModelVariables>
  <ScalarVariable name="time" valueReference="0" causality="independent"><Real unit="s"/></ScalarVariable>
  <ScalarVariable name="in_contact" valueReference="0" causality="output"><Boolean/></ScalarVariable>
  <ScalarVariable
      name='mode' valueReference="3"><Enumeration declaredType="X" start="1"/></ScalarVariable>
</ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_root_attributes_and_variables() {
        assert_eq!(
            first_attr(XML, "fmiModelDescription", "guid").as_deref(),
            Some("{abc}")
        );
        assert_eq!(
            first_attr(XML, "fmiModelDescription", "modelName").as_deref(),
            Some("M & N")
        );
        assert_eq!(first_attr(XML, "fmiModelDescription", "nope"), None);
        let vars = scalar_variables(XML).expect("variables");
        let got: Vec<(&str, u32, &str)> = vars
            .iter()
            .map(|v| (v.name.as_str(), v.vr, v.type_element.as_str()))
            .collect();
        assert_eq!(
            got,
            vec![
                ("time", 0, "Real"),
                ("in_contact", 0, "Boolean"),
                ("mode", 3, "Enumeration")
            ]
        );
    }

    #[test]
    fn matches_the_generated_model_description() {
        let xml = lunar_rover::model_description::MODEL_DESCRIPTION_XML;
        assert_eq!(
            first_attr(xml, "fmiModelDescription", "guid").as_deref(),
            Some(lunar_rover::model_description::GUID)
        );
        let vars = scalar_variables(xml).expect("variables");
        assert_eq!(vars.len(), lunar_rover::model_description::VARIABLES.len());
        for v in &vars {
            let r = crate::vars::resolve(&v.name).expect("in table");
            assert_eq!(r.vr, v.vr, "{}", v.name);
            assert_eq!(r.var.base.element(), v.type_element, "{}", v.name);
        }
    }
}
