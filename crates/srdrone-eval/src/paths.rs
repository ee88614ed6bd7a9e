//! Node paths of a plan, in the edit language's format
//! (`MainTree/Sequence[0]/RetryUntilSuccessful[2]/ForwardDetectFrame[0]`);
//! a thin layer over [`srdrone_bt::edit`].

/// Node paths of a plan's XML in pre-order (empty when the XML does not
/// parse).
pub fn node_paths_of_xml(xml: &str) -> Vec<String> {
    srdrone_bt::parse::parse_str(xml)
        .map(|d| srdrone_bt::edit::node_paths(&d))
        .unwrap_or_default()
}

/// The parent path of `path` (`None` for a tree's root element).
pub fn parent_path(path: &str) -> Option<&str> {
    let (head, _) = path.rsplit_once('/')?;
    head.contains('/').then_some(head)
}

/// The index of the last segment (`2` for `…/Land[2]`).
pub fn last_index(path: &str) -> Option<usize> {
    let seg = path.rsplit('/').next()?;
    seg.rsplit_once('[')?.1.strip_suffix(']')?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.2"/>
        <RetryUntilSuccessful num_attempts="5"><ForwardDetectFrame FramePosition="{p}"/></RetryUntilSuccessful>
        <Land/></Sequence></BehaviorTree></root>"#;

    #[test]
    fn paths() {
        let p = node_paths_of_xml(XML);
        assert_eq!(
            p,
            [
                "MainTree/Sequence[0]",
                "MainTree/Sequence[0]/TakeOff[0]",
                "MainTree/Sequence[0]/RetryUntilSuccessful[1]",
                "MainTree/Sequence[0]/RetryUntilSuccessful[1]/ForwardDetectFrame[0]",
                "MainTree/Sequence[0]/Land[2]",
            ]
        );
        assert_eq!(parent_path(&p[3]), Some(p[2].as_str()));
        assert_eq!(parent_path(&p[0]), None);
        assert_eq!(last_index(&p[4]), Some(2));
    }
}
