//! Splits the source into tokens with their 1-based character columns.

use super::ExpressionError;

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Kind {
    /// A finite number literal.
    Number(f64),
    /// A name: variable, constant or function.
    Name(String),
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `*`
    Star,
    /// `/`
    Slash,
    /// `^`
    Caret,
    /// `(`
    Open,
    /// `)`
    Close,
    /// `,`
    Comma,
    /// End of input (always the last token).
    End,
}

/// A token, its column and its text (for error messages).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Token {
    /// What it is.
    pub kind: Kind,
    /// 1-based character column of its first character.
    pub column: usize,
    /// The source text (empty for [`Kind::End`]).
    pub text: String,
}

impl Token {
    /// `'text'`, or `end of input`.
    pub fn describe(&self) -> String {
        match self.kind {
            Kind::End => "end of input".to_string(),
            _ => format!("'{}'", self.text),
        }
    }
}

/// Tokenises `source`; whitespace separates tokens and is otherwise ignored.
///
/// Numbers are `digits [. digits] [(e|E) [+|-] digits]` or `. digits [exponent]`; names are
/// `[A-Za-z_][A-Za-z0-9_]*`. The result always ends with one [`Kind::End`] token.
pub(super) fn tokenize(source: &str) -> Result<Vec<Token>, ExpressionError> {
    let chars: Vec<char> = source.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let single = match c {
            '+' => Some(Kind::Plus),
            '-' => Some(Kind::Minus),
            '*' => Some(Kind::Star),
            '/' => Some(Kind::Slash),
            '^' => Some(Kind::Caret),
            '(' => Some(Kind::Open),
            ')' => Some(Kind::Close),
            ',' => Some(Kind::Comma),
            _ => None,
        };
        if let Some(kind) = single {
            tokens.push(Token {
                kind,
                column,
                text: c.to_string(),
            });
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            let digits = |i: &mut usize| {
                let from = *i;
                while *i < chars.len() && chars[*i].is_ascii_digit() {
                    *i += 1;
                }
                *i - from
            };
            let mut mantissa = digits(&mut i);
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                mantissa += digits(&mut i);
            }
            let mut valid = mantissa > 0;
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                i += 1;
                if i < chars.len() && (chars[i] == '+' || chars[i] == '-') {
                    i += 1;
                }
                valid &= digits(&mut i) > 0;
            }
            let text: String = chars[start..i].iter().collect();
            match text.parse::<f64>() {
                Ok(value) if valid && value.is_finite() => tokens.push(Token {
                    kind: Kind::Number(value),
                    column,
                    text,
                }),
                _ => return Err(ExpressionError::InvalidNumber { text, column }),
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let text: String = chars[start..i].iter().collect();
            tokens.push(Token {
                kind: Kind::Name(text.clone()),
                column,
                text,
            });
        } else {
            return Err(ExpressionError::UnexpectedCharacter {
                character: c,
                column,
            });
        }
    }
    tokens.push(Token {
        kind: Kind::End,
        column: chars.len() + 1,
        text: String::new(),
    });
    Ok(tokens)
}
